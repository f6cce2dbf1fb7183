#pragma once
// What the runner does when it is asked to stop (Ctrl-C = SIGINT, or SIGTERM from a job
// scheduler or CI timeout): it finishes the frame it is rendering, and any capture that frame
// writes, renders no more, skips the end-of-run capture and the stats line, and exits with
// 128 + the signal number. Captures are written to a temporary name and renamed (Core/ImageIO),
// so every capture file a stopped run leaves is complete.
//
// Outside a script, a second signal ends the process at once (the default action): the way out
// of a frame that takes too long. That can leave one "<capture>.tmp-<pid>" file, never a truncated capture.

namespace viscache {

class InterruptHandler {
public:
    /// Installs the handlers for SIGINT and SIGTERM; the previous ones come back on destruction.
    /// One instance at a time (the runner's).
    InterruptHandler();
    ~InterruptHandler();
    InterruptHandler(const InterruptHandler&) = delete;
    InterruptHandler& operator=(const InterruptHandler&) = delete;

    /// Hands SIGINT to Python while a script runs, so it becomes KeyboardInterrupt at the
    /// script's next bytecode (after the C++ call in progress, e.g. m.renderFrame(), returns);
    /// SIGTERM stays ours and is passed on to Python as a SIGINT. Needs to be on before the
    /// interpreter starts: Python only installs its own SIGINT handler over the default one.
    void letPythonHandleSigint(bool python);

    /// After a script: a SIGINT that Python noted but did not act on yet (it arrived after the
    /// script's last bytecode) counts as received. Needs the interpreter.
    void adoptPendingPythonInterrupt();

    /// A script ended in KeyboardInterrupt (Python's answer to SIGINT): the run stops as for SIGINT.
    static void noteKeyboardInterrupt();

    /// The signal that asked the run to stop, 0 while none did.
    static int received();
    /// "SIGINT", "SIGTERM".
    static const char* signalName(int signal);
};

} // namespace viscache
