# Startup time. Debian's OpenImageIO needs about 260 shared libraries (OpenCV, and through it
# GDAL, OpenVDB, Xerces, GEOS, PROJ, ...), most of them bound at load time (BIND_NOW). The dynamic
# loader looks up each symbol reference in the loaded libraries one after another, in load order,
# a library's references to its own symbols included. A few large libraries load late (Xerces
# about 200th) and make most of the references, so that every process linking OpenImageIO
# (inkgrid, each test) spent a quarter of a second in the loader before main(). Naming them first
# moves them to the front: measured on Debian 12, `inkgrid --version` takes 0.17 s instead of
# 0.25, the default render 0.48 s instead of 0.57, the test suite 30 s instead of 39.
# The same libraries are loaded either way. A symbol defined once binds as before; one that
# several libraries carry copies of (C++ template instantiations, inline functions) may bind to
# another, identical copy. The six are the heaviest that tools/loader-weights.sh lists (the
# references bound to a library times its place in the load order). Only those that OpenImageIO
# pulls in here are named (read from `ldd` when configuring); where it pulls in none of them,
# nothing changes.
set(inkgrid_early_libraries xerces-c openvdb geos gdal crypto proj)

get_target_property(oiio_library OpenImageIO::OpenImageIO LOCATION)
find_program(LDD_PROGRAM ldd)
if(oiio_library AND LDD_PROGRAM)
  execute_process(COMMAND "${LDD_PROGRAM}" "${oiio_library}" OUTPUT_VARIABLE oiio_closure
                  ERROR_QUIET RESULT_VARIABLE ldd_result)
  set(early_paths "")
  if(ldd_result EQUAL 0)
    foreach(name IN LISTS inkgrid_early_libraries)
      # A line such as "libgeos.so.3.11.1 => /lib/x86_64-linux-gnu/libgeos.so.3.11.1 (0x...)".
      if(oiio_closure MATCHES "=> (/[^ \n]*/lib${name}(-[^ \n/]*)?\\.so[^ \n]*) \\(")
        list(APPEND early_paths "${CMAKE_MATCH_1}")
      endif()
    endforeach()
  endif()
  if(early_paths)
    list(JOIN early_paths " " early_list)
    message(STATUS "Loaded first, for OpenImageIO's startup time: ${early_list}")
    set_property(TARGET OpenImageIO::OpenImageIO APPEND PROPERTY INTERFACE_LINK_OPTIONS
                 "LINKER:--push-state,--no-as-needed" ${early_paths} "LINKER:--pop-state")
  endif()
endif()
