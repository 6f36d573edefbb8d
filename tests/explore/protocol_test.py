#!/usr/bin/env python3
"""The explorer's protocol over loopback: refusals (no token, wrong token, foreign Origin), an
oversized message, random bytes, malformed JSON, too many messages, 50 fast connects and
disconnects, the tab cap, a client that never reads, Ctrl-C. After each case the server must
still answer. Usage: protocol_test.py VOXBENCH_BINARY RESULTS_DB"""
import os
import socket
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, summary  # noqa: E402
import wsclient  # noqa: E402
from server_harness import ExploreServer  # noqa: E402


def answers(srv):
    try:
        status, _, body = wsclient.http_get(srv.port, f"/?token={srv.token}", timeout=10)
        return status == 200 and b"explore.js" in body
    except OSError:
        return False


def closed_with(client, timeout=10):
    """(code, reason) of the server's close, reading whatever comes before it."""
    client.sock.settimeout(timeout)
    try:
        while True:
            client.recv()
    except wsclient.Closed as c:
        return c.code, c.reason
    except (ConnectionError, OSError) as e:
        return None, str(e)


def main():
    binary, db = sys.argv[1], sys.argv[2]
    srv = ExploreServer(binary, [db, "--max-tabs", "3"])
    try:
        t = srv.token
        check("the page is served with the token", answers(srv))
        status, hdrs, body = wsclient.http_get(srv.port, f"/explore.js?token={t}")
        check("the script is served with the token", status == 200 and b"WebSocket" in body, status)
        check("the page forbids foreign scripts (CSP)", "script-src 'self'" in hdrs.get("content-security-policy", ""))

        for name, target in [("no token", "/"), ("wrong token", "/?token=" + "0" * len(t)),
                             ("a token prefix", f"/?token={t[:-1]}"), ("no token on the script", "/explore.js")]:
            status, _, _ = wsclient.http_get(srv.port, target)
            check(f"HTTP with {name} is refused (403)", status == 403, status)
        for target in ["/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/shaders/voxel.vert", "/index.html/.."]:
            status, _, body = wsclient.http_get(srv.port, f"{target}?token={t}")
            check(f"{target} reaches no file (404)", status == 404 and b"root:" not in body, status)
        check("still answering after the refusals", answers(srv))

        for name, token, origin in [("no token", "", None), ("a wrong token", "f" * len(t), None),
                                    ("a foreign Origin", t, "http://evil.example"),
                                    ("a look-alike Origin", t, f"http://127.0.0.1:{srv.port}.evil.example")]:
            try:
                wsclient.WsClient(srv.port, token, origin=origin).close()
                check(f"WebSocket with {name} is refused", False, "upgraded")
            except PermissionError as e:
                check(f"WebSocket with {name} is refused", "403" in str(e), e)
        c = wsclient.WsClient(srv.port, t, origin=f"http://127.0.0.1:{srv.port}")
        c.send({"t": "size", "seq": 1, "w": 320, "h": 240})
        header, image = c.recv_frame()
        check("a WebSocket from the page's own Origin gets a frame", header["seq"] == 1 and image[:2] == b"\xff\xd8",
              header)
        check("the frame is 320x240", header["w"] == 320 and header["h"] == 240)
        c.close()
        check("still answering after the WebSocket refusals", answers(srv))

        c = wsclient.WsClient(srv.port, t)
        c.send_frame(1, b'{"t":"move","seq":1,"x":1,"y":1,"pad":"' + b"x" * 6000 + b'"}')
        code, reason = closed_with(c)
        check("an oversized message closes the connection (1009)", code == 1009, (code, reason))
        c.close()
        check("still answering after the oversized message", answers(srv))

        c = wsclient.WsClient(srv.port, t)
        c.send_frame(1, b"{not json")
        code, reason = closed_with(c)
        check("malformed JSON closes with a reason (1008)", code == 1008 and "malformed" in reason, (code, reason))
        c = wsclient.WsClient(srv.port, t)
        c.send({"t": "down", "seq": 1, "x": "left", "y": 2, "b": 0})
        code, reason = closed_with(c)
        check("a mistyped field closes with a reason naming it", code == 1008 and '"x"' in reason, (code, reason))
        c = wsclient.WsClient(srv.port, t)
        c.send_frame(2, os.urandom(300))
        code, reason = closed_with(c)
        check("random bytes in a binary message close it (1003)", code == 1003, (code, reason))
        c = wsclient.WsClient(srv.port, t)
        c.sock.sendall(os.urandom(2000))
        code, reason = closed_with(c)
        check("random bytes instead of frames close it", code is None or code >= 1002, (code, reason))
        c.close()
        for _ in range(5):
            s = socket.create_connection(("127.0.0.1", srv.port), timeout=5)
            s.sendall(os.urandom(4096))
            s.close()
        check("still answering after random bytes", answers(srv))

        c = wsclient.WsClient(srv.port, t)
        for i in range(1500):
            c.send({"t": "move", "seq": i, "x": i % 300, "y": 5})
        code, reason = closed_with(c)
        check("too many messages a second close it (1008)", code == 1008 and "a second" in reason, (code, reason))
        check("still answering after the flood", answers(srv))

        for i in range(50):
            if i % 2:
                s = socket.create_connection(("127.0.0.1", srv.port), timeout=5)
                s.close()
            else:
                wsclient.WsClient(srv.port, t).close()
        check("still answering after 50 fast connects and disconnects", answers(srv))
        time.sleep(1.0)  # the closed tabs are freed

        tabs = [wsclient.WsClient(srv.port, t) for _ in range(3)]
        for k, tab in enumerate(tabs):
            tab.send({"t": "size", "seq": 1, "w": 160, "h": 120})
        got = [tab.recv_frame()[0]["seq"] == 1 for tab in tabs]
        check("3 tabs (--max-tabs 3) each get frames", all(got), got)
        extra = wsclient.WsClient(srv.port, t)
        kind, text = extra.recv()
        code, reason = closed_with(extra)
        check("a 4th tab gets a clear message and is closed",
              kind == "text" and "tabs are open" in text and code == 1013, (text, code, reason))
        tabs[0].close()
        time.sleep(1.0)
        again = wsclient.WsClient(srv.port, t)
        again.send({"t": "size", "seq": 7, "w": 160, "h": 120})
        check("a closed tab frees its place", again.recv_frame()[0]["seq"] == 7)
        for tab in tabs[1:] + [again]:
            tab.close()
        time.sleep(1.0)

        # A client that never reads: the frames it does not read must not stall another tab.
        stalled = wsclient.WsClient(srv.port, t)
        stalled.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        stalled.send({"t": "size", "seq": 1, "w": 640, "h": 480})
        stalled.send({"t": "down", "seq": 2, "x": 100, "y": 100, "b": 0})
        stop = threading.Event()

        def drag():
            i = 3
            while not stop.is_set() and i < 300:
                try:
                    stalled.send({"t": "move", "seq": i, "x": 100 + i, "y": 100})
                except OSError:
                    return
                i += 1
                time.sleep(0.02)
        th = threading.Thread(target=drag)
        th.start()
        time.sleep(1.0)
        other = wsclient.WsClient(srv.port, t)
        other.send({"t": "size", "seq": 1, "w": 320, "h": 240})
        t0 = time.monotonic()
        first = other.recv_frame(timeout=20)[0]
        other.send({"t": "set", "seq": 2, "path": "View/Camera/Yaw", "value": 10})
        while True:
            h = other.recv_frame(timeout=20)[0]
            if h["seq"] >= 2:
                break
        elapsed = time.monotonic() - t0
        check("a tab beside one that never reads gets its frames", first["seq"] == 1 and h["values"]["View/Camera/Yaw"] == 10,
              h["values"]["View/Camera/Yaw"])
        print(f"        (its two frames took {elapsed:.2f} s while the other tab did not read)")
        stop.set()
        th.join()
        other.close()
        check("still answering beside a client that never reads", answers(srv))
        stalled.close()

        c = wsclient.WsClient(srv.port, t)
        c.send({"t": "size", "seq": 1, "w": 160, "h": 120})
        c.recv_frame()
        c.send({"t": "set", "seq": 2, "path": "No/Such/Widget", "value": 1})
        c.sock.settimeout(10)
        msg = None
        while msg is None:
            kind, data = c.recv()
            if kind == "text" and '"error"' in data:
                msg = data
        check("an unknown widget is answered with an error, not a close", "No/Such/Widget" in msg, msg)
        c.close()

        import subprocess
        busy = subprocess.run([binary, "explore", db, "--port", str(srv.port)], capture_output=True, text=True,
                              timeout=60)
        check("a port in use is a clear error", busy.returncode == 1 and "in use" in busy.stderr, busy.stderr)
        for args, expected in [(["/nonexistent/r.db"], "not found"), ([binary], "not"),
                               ([db, "--gl", "vulkan"], "vulkan"), ([], "results database")]:
            r = subprocess.run([binary, "explore", *args, "--port", "0"], capture_output=True, text=True, timeout=60)
            check(f"explore {' '.join(os.path.basename(a) for a in args) or '(nothing)'} fails clearly",
                  r.returncode != 0 and expected in r.stderr and "Segmentation" not in r.stderr, (r.returncode, r.stderr))
        check("still answering after the failed starts", answers(srv))

        code, rest = srv.interrupt()
        check("Ctrl-C stops it cleanly (exit 0)", code == 0 and "stopped" in rest, (code, rest))
    finally:
        srv.kill()
    return summary()


if __name__ == "__main__":
    sys.exit(main())
