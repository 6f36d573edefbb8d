#!/usr/bin/env python3
"""`voxbench explore --window` as a person would use it: a real GLFW window on an Xvfb display that
this test starts and stops by pid, driven by real X input (xdotool: a drag, the wheel, Ctrl+S) and
looked at from outside the process (`xwd` screenshots). Checks: without a display it fails with a
clear message; the window shows the map (voxel colours, not blank); a drag orbits and the wheel
zooms (the saved scenes' camera changes, the picture changes); the saved scene, rendered by
`voxbench scene`, matches the window's screenshot within the golden-image tolerance; Ctrl-C stops it.
Usage: window_test.py VOXBENCH_BINARY RESULTS_DB OUT_DIR"""
import os
import queue
import re
import shutil
import signal
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, summary  # noqa: E402
from images import GOLDEN, compare, read_xwd  # noqa: E402

from PIL import Image  # noqa: E402


def start_xvfb():
    """An Xvfb on a free display number (-displayfd); returns (process, ":N")."""
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(write_fd), "-screen", "0", "1400x900x24", "-nolisten", "tcp"],
                            pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_fd)
    number = b""
    deadline = time.monotonic() + 20
    with os.fdopen(read_fd, "rb") as pipe:
        while time.monotonic() < deadline and not number.endswith(b"\n"):
            chunk = pipe.read(1)
            if not chunk:
                break
            number += chunk
    if not number.strip():
        proc.kill()
        raise RuntimeError("Xvfb did not start")
    return proc, ":" + number.decode().strip()


class Window:
    """`voxbench explore --window` on `display`, its output read by a thread."""

    def __init__(self, binary, args, display):
        env = dict(os.environ, DISPLAY=display)
        self.proc = subprocess.Popen([binary, "explore", "--window", *args], stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, text=True, env=env)
        self.lines = queue.Queue()
        self.output = []
        threading.Thread(target=self._pump, daemon=True).start()

    def _pump(self):
        for line in self.proc.stdout:
            self.lines.put(line)
        self.lines.put(None)

    def wait_line(self, pattern, timeout=90):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                line = self.lines.get(timeout=0.5)
            except queue.Empty:
                continue
            if line is None:
                break
            self.output.append(line)
            m = re.search(pattern, line)
            if m:
                return m
        raise TimeoutError(f"no line matching {pattern!r}; output:\n" + "".join(self.output))


def xdotool(display, *args):
    subprocess.run(["xdotool", *args], check=True, env=dict(os.environ, DISPLAY=display), timeout=30)


def window_geometry(display):
    out = subprocess.run(["xdotool", "search", "--sync", "--name", "^voxbench explore", "getwindowgeometry", "--shell"],
                         check=True, capture_output=True, text=True, env=dict(os.environ, DISPLAY=display),
                         timeout=30).stdout
    g = dict(line.split("=", 1) for line in out.split() if "=" in line)
    return int(g["X"]), int(g["Y"]), int(g["WIDTH"]), int(g["HEIGHT"])


def screenshot(display, geometry, path):
    """The window's part of a screenshot of the whole screen, taken from outside the process."""
    dump = path + ".xwd"
    subprocess.run(["xwd", "-root", "-silent", "-display", display, "-out", dump], check=True, timeout=30)
    x, y, w, h = geometry
    img = read_xwd(dump).crop((x, y, x + w, y + h))
    os.remove(dump)
    img.save(path)
    return img


def settled_screenshot(display, geometry, path, timeout=30):
    """A screenshot once two taken 0.5 s apart agree (the sharp frame has replaced the moving ones)."""
    deadline = time.monotonic() + timeout
    last = screenshot(display, geometry, path)
    while time.monotonic() < deadline:
        time.sleep(0.5)
        now = screenshot(display, geometry, path)
        if now.tobytes() == last.tobytes():
            return now
        last = now
    return last


def scene_value(path, key):
    with open(path) as f:
        m = re.search('"' + re.escape(key) + r'":\s*([-0-9.eE+]+)', f.read())
    return float(m.group(1)) if m else None


def main():
    binary, db, out = sys.argv[1], os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    scenes = os.path.join(out, "scenes")

    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    r = subprocess.run([binary, "explore", "--window", db], capture_output=True, text=True, env=env, timeout=120)
    check("without a display --window fails with a clear message", r.returncode == 1 and "no display" in r.stderr and
          "DISPLAY" in r.stderr, (r.returncode, r.stderr))

    xvfb, display = start_xvfb()
    print(f"        Xvfb pid {xvfb.pid} on {display}", flush=True)
    win = None
    try:
        win = Window(binary, [db, "--scenes", scenes], display)
        m = win.wait_line(r"in a window on (.*)")
        print(f"        GL: {m.group(1)}", flush=True)
        win.wait_line(r"the window shows a settled (\d+)x(\d+) frame")
        geometry = window_geometry(display)
        print(f"        window at {geometry}", flush=True)
        first = settled_screenshot(display, geometry, os.path.join(out, "window_first.png"))
        pixels = list(first.getdata())
        white = sum(1 for p in pixels if min(p) >= 245)
        voxel = sum(1 for p in pixels if p[2] > p[1] + 40 and p[0] < 120)  # the low end of viridis: purple-blue
        check("the window shows a picture, not a blank screen", len(set(pixels)) > 200 and white < 0.95 * len(pixels),
              (len(set(pixels)), white))
        check("the map's voxel colours are on the screen", voxel > 2000, voxel)

        x, y, w, h = geometry
        cx, cy = x + w // 2, y + h // 2
        xdotool(display, "mousemove", str(cx), str(cy))
        xdotool(display, "key", "ctrl+s")
        before = win.wait_line(r"saved (\S+\.yaml)").group(1)
        xdotool(display, "mousedown", "1")
        for i in range(1, 13):
            xdotool(display, "mousemove", str(cx + 12 * i), str(cy + 3 * i))
            time.sleep(0.03)
        xdotool(display, "mouseup", "1")
        for _ in range(3):
            xdotool(display, "click", "5")  # wheel down: zoom out
        xdotool(display, "mousemove", str(x + w + 40), str(y + h + 40))  # off the window, as a person would
        time.sleep(0.5)
        xdotool(display, "key", "ctrl+s")
        after = win.wait_line(r"saved (\S+\.yaml)").group(1)
        yaw0, yaw1 = scene_value(before, "View/Camera/Yaw"), scene_value(after, "View/Camera/Yaw")
        d0, d1 = scene_value(before, "View/Camera/Distance"), scene_value(after, "View/Camera/Distance")
        check("a left-drag in the window orbits the camera", yaw0 is not None and yaw1 is not None and
              abs(yaw1 - yaw0) > 10, (yaw0, yaw1))
        check("the wheel zooms out", d1 is not None and d1 > 0 and (d0 == 0 or d1 > d0), (d0, d1))

        shown = settled_screenshot(display, geometry, os.path.join(out, "window_view.png"))
        frac, mean = compare(first, shown)
        check("the picture on the screen follows the camera", frac > 0.01, (frac, mean))
        print(f"        screenshot of the window: {os.path.join(out, 'window_view.png')}", flush=True)

        r = subprocess.run([binary, "scene", after, "--out", out], capture_output=True, text=True, timeout=120)
        check("voxbench scene renders the window's saved scene", r.returncode == 0, r.stdout + r.stderr)
        rendered = os.path.join(out, os.path.basename(after).replace(".yaml", ".png"))
        if r.returncode == 0 and os.path.exists(rendered):
            offscreen = Image.open(rendered)
            check("the screenshot and the offscreen render have one size", offscreen.size == shown.size,
                  (offscreen.size, shown.size))
            if offscreen.size == shown.size:
                frac, mean = compare(shown, offscreen)
                print(f"        window vs voxbench scene, whole frame: {frac * 100:.3f}% pixels differ, mean {mean:.3f}")
                # The panel columns are left out: a long-lived ImGui context (the window's, a tab's) settles the
                # auto-fitted View and Trial panels a few pixels apart from a scene's fresh one at some sizes.
                box = (270, 0, shown.size[0] - 210, shown.size[1])
                frac, mean = compare(shown.crop(box), offscreen.crop(box))
                print(f"        window vs voxbench scene, {box}: {frac * 100:.3f}% pixels differ, mean {mean:.3f}")
                check("the window shows the offscreen render of its view between the panel columns (golden tolerance)",
                      frac <= GOLDEN[1] and mean <= GOLDEN[2], (frac, mean))

        win.proc.send_signal(signal.SIGINT)
        code = win.proc.wait(timeout=30)
        check("Ctrl-C closes the window and exits 0", code == 0, code)
    finally:
        if win and win.proc.poll() is None:
            win.proc.kill()
            win.proc.wait(timeout=10)
        xvfb.terminate()
        try:
            xvfb.wait(timeout=10)
        except subprocess.TimeoutExpired:
            xvfb.kill()
    return summary()


if __name__ == "__main__":
    sys.exit(main())
