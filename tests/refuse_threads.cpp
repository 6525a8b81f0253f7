// Test-only, preloaded into inkgrid (LD_PRELOAD): once main has begun, pthread_create refuses
// with EAGAIN, as a system with no room left for a thread's stack does (a tight ulimit -v). The
// threads the libraries start while they load, before main, are made as usual: their failure
// is not inkgrid's to report. INKGRID_TEST_THREADS_AFTER_MAIN=N lets the first N through.
#include <cerrno>
#include <cstdlib>

#include <atomic>

#include <dlfcn.h>
#include <pthread.h>

namespace {

using Main = int (*)(int, char**, char**);
Main g_main = nullptr;
std::atomic<bool> g_in_main{false};
std::atomic<int> g_made_in_main{0};

int counting_main(int argc, char** argv, char** env) {
    g_in_main = true;
    return g_main(argc, argv, env);
}

template <class F>
F next(const char* name) {
    return reinterpret_cast<F>(::dlsym(RTLD_NEXT, name));
}

} // namespace

extern "C" int __libc_start_main(Main main, int argc, char** argv, void (*init)(), void (*fini)(),
                                 void (*rtld_fini)(), void* stack_end) {
    using Start = int (*)(Main, int, char**, void (*)(), void (*)(), void (*)(), void*);
    g_main = main;
    return next<Start>("__libc_start_main")(counting_main, argc, argv, init, fini, rtld_fini,
                                            stack_end);
}

extern "C" int pthread_create(pthread_t* thread, const pthread_attr_t* attr, void* (*start)(void*),
                              void* arg) {
    using Create = int (*)(pthread_t*, const pthread_attr_t*, void* (*)(void*), void*);
    static const Create real = next<Create>("pthread_create");
    if (g_in_main) {
        const char* allowed = std::getenv("INKGRID_TEST_THREADS_AFTER_MAIN");
        if (g_made_in_main++ >= (allowed ? std::atoi(allowed) : 0)) return EAGAIN;
    }
    return real(thread, attr, start, arg);
}
