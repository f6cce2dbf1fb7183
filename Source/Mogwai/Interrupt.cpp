#include "Mogwai/Interrupt.h"
#include <Python.h>
#include <atomic>
#include <csignal>

namespace viscache {
namespace {

volatile std::sig_atomic_t gReceived = 0;
// Lock-free, so reading it in the signal handler is safe.
std::atomic<bool> gForwardToPython{false};
static_assert(std::atomic<bool>::is_always_lock_free, "read in a signal handler");

struct sigaction gPreviousInt, gPreviousTerm;

extern "C" void onStopSignal(int signal) {
    if (gReceived != 0) {
        // Asked twice: stop now, the default way (the process ends with this signal).
        std::signal(signal, SIG_DFL);
        std::raise(signal);
        return;
    }
    gReceived = signal;
    // Async-signal-safe by its documentation; Python raises KeyboardInterrupt in the script.
    if (gForwardToPython.load()) PyErr_SetInterruptEx(SIGINT);
}

void install(int signal, void (*handler)(int), struct sigaction* previous) {
    struct sigaction action {};
    action.sa_handler = handler;
    sigemptyset(&action.sa_mask);
    // SA_RESTART: a read() or write() in progress (a capture) finishes instead of failing EINTR.
    action.sa_flags = SA_RESTART;
    sigaction(signal, &action, previous);
}

} // namespace

InterruptHandler::InterruptHandler() {
    gReceived = 0;
    install(SIGINT, onStopSignal, &gPreviousInt);
    install(SIGTERM, onStopSignal, &gPreviousTerm);
}

InterruptHandler::~InterruptHandler() {
    gForwardToPython = false;
    sigaction(SIGINT, &gPreviousInt, nullptr);
    sigaction(SIGTERM, &gPreviousTerm, nullptr);
}

void InterruptHandler::letPythonHandleSigint(bool python) {
    if (python) {
        install(SIGINT, SIG_DFL, nullptr);
        gForwardToPython = true;
    } else {
        gForwardToPython = false;
        install(SIGINT, onStopSignal, nullptr);
    }
}

void InterruptHandler::adoptPendingPythonInterrupt() {
    if (PyErr_CheckSignals() != 0) {
        if (PyErr_ExceptionMatches(PyExc_KeyboardInterrupt)) noteKeyboardInterrupt();
        PyErr_Clear();
    }
}

void InterruptHandler::noteKeyboardInterrupt() {
    if (gReceived == 0) gReceived = SIGINT;
}

int InterruptHandler::received() { return gReceived; }

const char* InterruptHandler::signalName(int signal) {
    switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "a signal";
    }
}

} // namespace viscache
