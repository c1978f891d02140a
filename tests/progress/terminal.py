"""Running a program under a pseudo-terminal, for the progress-line tests."""
import os
import pty
import select


def under_terminal(arguments):
    """Exit status and everything the program wrote to its (pseudo-)terminal."""
    pid, terminal = pty.fork()
    if pid == 0:
        os.execv(arguments[0], arguments)
    written = b""
    while True:
        ready, _, _ = select.select([terminal], [], [], 120)
        if not ready:
            break
        try:
            chunk = os.read(terminal, 65536)
        except OSError:  # the program has closed the terminal
            break
        if not chunk:
            break
        written += chunk
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status), written.decode(errors="replace")
