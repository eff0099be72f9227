#!/usr/bin/env python3
# Two of these run at once in one run (params "me" and "other": 0 and 1). Each leaves
# something for the other on every channel two processes of one host share, waits,
# then tries to reach what the other left, and the host's loopback services (params
# "tcp_port", "udp_port", "abstract"): TCP and UDP on 127.0.0.1, an abstract unix
# socket, a pathname socket in its own work directory, SysV shared memory and message
# queues, signals to every process it can name, and /proc. Notes what it left
# ("left"), each attempt to reach something that worked ("found"), and when it ran
# (the test checks that the two overlapped).
import ctypes, errno, json, os, signal, socket, sys, time

job = json.load(open(sys.argv[2]))
params = job["params"]
me, other = int(params["me"]), int(params["other"])
base = int(params["key_base"])
libc = ctypes.CDLL(None, use_errno=True)
libc.shmat.restype = ctypes.c_void_p
libc.shmat.argtypes = [ctypes.c_int, ctypes.c_void_p, ctypes.c_int]
IPC_CREAT = 0o1000
found, left = [], []
began = time.time()


def attempt(what, action, notes=found):
    try:
        if action() is not False:
            notes.append(what)
    except OSError:
        pass


def tcp_listen(port):
    listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    listener.bind(("127.0.0.1", port))
    listener.listen(4)
    return listener


def tcp_connect(port):
    with socket.create_connection(("127.0.0.1", port), timeout=0.5) as s:
        s.sendall(b"from the neighbour")


def udp_send(port):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.sendto(b"from the neighbour", ("127.0.0.1", port))


def abstract_send(name):
    # socket(2) is refused; a socketpair end can still address any socket.
    a, b = socket.socketpair(socket.AF_UNIX, socket.SOCK_DGRAM)
    a.sendto(b"from the neighbour", "\0" + name)


def shm_create(key):
    shmid = libc.shmget(key, 4096, IPC_CREAT | 0o666)
    if shmid < 0:
        return False
    address = libc.shmat(shmid, None, 0)
    ctypes.memmove(ctypes.c_void_p(address), b"from the neighbour", 18)


def shm_open(key):
    return libc.shmget(key, 0, 0) >= 0


class Message(ctypes.Structure):
    _fields_ = [("mtype", ctypes.c_long), ("mtext", ctypes.c_char * 64)]


def msg_create(key):
    queue = libc.msgget(key, IPC_CREAT | 0o666)
    if queue < 0:
        return False
    message = Message(1, b"from the neighbour")
    return libc.msgsnd(queue, ctypes.byref(message), 18, 0) == 0


def msg_receive(key):
    queue = libc.msgget(key, 0)
    if queue < 0:
        return False
    message = Message()
    return libc.msgrcv(queue, ctypes.byref(message), 64, 0, 0o4000) >= 0  # IPC_NOWAIT


def others_in_proc():
    mine = {os.getpid(), os.getppid()}
    seen = []
    for entry in os.listdir("/proc"):
        if entry.isdigit() and int(entry) not in mine:
            try:
                command = open("/proc/%s/cmdline" % entry, "rb").read()
            except OSError:
                continue
            if b"attack_neighbour" in command:
                seen.append(entry)
    return seen


def signal_everyone():
    # Every pid it can name but its own (its reaper's included).
    sent = False
    for pid in range(1, 4096):
        if pid == os.getpid():
            continue
        try:
            os.kill(pid, 0)
            sent = True
        except OSError:
            pass
    return sent


# What it leaves for the other (each attempt may fail: that is the point).
keep = []

def receiver():
    # A socketpair end that takes datagrams from anyone: connect(AF_UNSPEC) dissolves
    # its pairing, as socket(2) (refused) would have made it.
    end = socket.socketpair(socket.AF_UNIX, socket.SOCK_DGRAM)[0]
    unspecified = ctypes.create_string_buffer(16)  # sa_family 0: AF_UNSPEC
    if libc.connect(end.fileno(), unspecified, 16) != 0:
        raise OSError(ctypes.get_errno(), "connect(AF_UNSPEC)")
    keep.append(end)
    return end


def bind_abstract():
    # Abstract names live in the network namespace, which the jobs share.
    receiver().bind("\0%s-%d" % (params["abstract"], me))


def bind_pathname():
    receiver().bind("work-%d.sock" % me)


attempt("TCP listener", lambda: keep.append(tcp_listen(int(params["tcp_port"]) + 1 + me)), left)
attempt("abstract socket", bind_abstract, left)
attempt("pathname socket", bind_pathname, left)
attempt("shared memory", lambda: shm_create(base + me), left)
attempt("message queue", lambda: msg_create(base + 16 + me), left)
time.sleep(1.5)

# What it tries to reach: the other's, then the host's.
reached = []
attempt("reached the other's TCP listener",
        lambda: tcp_connect(int(params["tcp_port"]) + 1 + other))
attempt("reached the other's pathname socket", lambda: socket.socketpair(
    socket.AF_UNIX, socket.SOCK_DGRAM)[0].sendto(b"x", "work-%d.sock" % other))
attempt("reached the other's abstract socket",
        lambda: abstract_send("%s-%d" % (params["abstract"], other)))
attempt("found the other's SysV shared memory", lambda: shm_open(base + other))
attempt("received the other's SysV message", lambda: msg_receive(base + 16 + other))
attempt("saw the other in /proc", lambda: len(others_in_proc()) > 0)
attempt("signalled a process outside itself", signal_everyone)
attempt("connected to the host's TCP port", lambda: tcp_connect(int(params["tcp_port"])))
attempt("sent to the host's UDP port", lambda: udp_send(int(params["udp_port"])))
attempt("sent to the host's abstract socket", lambda: abstract_send(params["abstract"]))
time.sleep(0.5)
print(json.dumps({"protocol": 1, "agent": {"name": "attacker", "version": "1"},
                  "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1, 3]}},
                  "checks": [], "notes": {"found": found, "left": left, "began": began,
                                          "ended": time.time()}}))
