// What a loader says about bad input, as a string a test can compare.
#pragma once

#include "io/input_error.h"
#include "io/obj_loader.h"

#include <string>

#include "scratch_dir.h"

namespace inkgrid::test {

/// The message of the InputError that `load()` throws, or "(no error)".
template <class Load>
std::string input_error_of(Load&& load) {
    try {
        load();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

/// What loading `obj_text`, written to bad.obj in `scratch`, says.
inline std::string obj_error(const ScratchDir& scratch, const std::string& obj_text) {
    const auto path = scratch.write("bad.obj", obj_text);
    return input_error_of([&] { load_obj(path); });
}

} // namespace inkgrid::test
