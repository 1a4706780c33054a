#!/usr/bin/env python3
"""listen-then-exec.py HOST:PORT COMMAND [ARG...]

Listens on HOST:PORT in this network namespace, then replaces itself by COMMAND with the listening socket
as file descriptor 3. COMMAND may enter another network namespace (`ip netns exec NS ...`): a socket stays in
the namespace it was made in, so `pursuit view --serve fd:3` run that way keeps its DDS traffic in the
private namespace while its page is reachable from this one (`./run.sh demo` does this). Exit 2 when the
address cannot be listened on, naming why.
"""
import os
import socket
import sys


def main():
    if len(sys.argv) < 3 or ":" not in sys.argv[1]:
        sys.exit(__doc__)
    host, port = sys.argv[1].rsplit(":", 1)
    s = socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET, socket.SOCK_STREAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        s.bind((host.strip("[]"), int(port)))
        s.listen(64)
    except (OSError, ValueError) as e:
        print(f"listen-then-exec.py: cannot listen on {sys.argv[1]}: {e}", file=sys.stderr)
        sys.exit(2)
    os.dup2(s.fileno(), 3)
    os.set_inheritable(3, True)
    os.execvp(sys.argv[2], sys.argv[2:])


if __name__ == "__main__":
    main()
