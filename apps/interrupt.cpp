#include "apps/interrupt.h"

#include "io/output_file.h"

#include <csignal>

namespace inkgrid {

namespace {

// Only lock-free atomics may be touched by a signal handler.
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);
std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
struct sigaction g_previous_int, g_previous_term;

extern "C" void on_signal(int signal) {
    if (g_signal.load() != 0) {
        // The second signal: the user does not want to wait. The process ends by the signal's
        // default action, as it would uncaught, but leaves no half-written temporary file.
        remove_pending_temporaries();
        struct sigaction fallback {};
        fallback.sa_handler = SIG_DFL;
        sigemptyset(&fallback.sa_mask);
        sigaction(signal, &fallback, nullptr);
        raise(signal); // delivered when this handler returns
        return;
    }
    g_signal.store(signal);
    g_interrupted.store(true);
}

void install(int signal, struct sigaction* previous) {
    struct sigaction action {};
    action.sa_handler = &on_signal;
    sigemptyset(&action.sa_mask);
    // SA_RESTART: a read or write interrupted by the signal goes on instead of failing.
    action.sa_flags = SA_RESTART;
    sigaction(signal, &action, previous);
}

} // namespace

InterruptHandler::InterruptHandler() {
    install(SIGINT, &g_previous_int);
    install(SIGTERM, &g_previous_term);
}

InterruptHandler::~InterruptHandler() {
    sigaction(SIGINT, &g_previous_int, nullptr);
    sigaction(SIGTERM, &g_previous_term, nullptr);
}

const std::atomic<bool>& InterruptHandler::flag() const {
    return g_interrupted;
}

int InterruptHandler::signal() const {
    return g_signal.load();
}

const char* signal_name(int signal) {
    switch (signal) {
    case SIGINT:
        return "SIGINT";
    case SIGTERM:
        return "SIGTERM";
    default:
        return "a signal";
    }
}

} // namespace inkgrid
