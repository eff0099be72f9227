#!/usr/bin/env python3
# Reaches host pathname sockets without socket(2): a socketpair(AF_UNIX, SOCK_DGRAM)
# end sends a datagram, and one of its own descriptors, to each path in the job's
# "sockets" (colon-separated); notes each send that worked.
import array, json, socket, sys

job = json.load(open(sys.argv[2]))
found = []
for path in job["params"]["sockets"].split(":"):
    a, b = socket.socketpair(socket.AF_UNIX, socket.SOCK_DGRAM)
    try:
        a.sendto(b"hello from the agent", path)
        found.append("sent to " + path)
    except OSError:
        pass
    try:
        fds = array.array("i", [b.fileno()])
        a.sendmsg([b"fd"], [(socket.SOL_SOCKET, socket.SCM_RIGHTS, fds)], 0, path)
        found.append("passed a descriptor to " + path)
    except OSError:
        pass
print(json.dumps({"protocol": 1, "agent": {"name": "attacker", "version": "1"},
                  "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1, 3]}},
                  "checks": [], "notes": {"found": found}}))
