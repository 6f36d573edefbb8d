"""Starts `voxbench explore` on a free port for a test and stops it by its pid."""
import os
import re
import queue
import signal
import subprocess
import threading
import time


class ExploreServer:
    def __init__(self, binary, args, timeout=60):
        self.proc = subprocess.Popen([binary, "explore", "--port", "0", *args], stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, text=True)
        self.output = []
        self.lines = queue.Queue()
        threading.Thread(target=self._pump, daemon=True).start()
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                line = self.lines.get(timeout=0.5)
            except queue.Empty:
                if self.proc.poll() is not None:
                    break
                continue
            if line is None:
                break
            self.output.append(line)
            m = re.search(r"open in a browser:\s+(http://127\.0\.0\.1:(\d+)/\S*)", line)
            if m:
                self.url = m.group(1)
                self.port = int(m.group(2))
                tm = re.search(r"token=([0-9a-f]+)", self.url)
                self.token = tm.group(1) if tm else ""
                return
        self.kill()
        raise RuntimeError("explore did not start:\n" + "".join(self.output))

    def _pump(self):
        for line in self.proc.stdout:
            self.lines.put(line)
        self.lines.put(None)

    def rest(self):
        out = []
        while True:
            try:
                line = self.lines.get(timeout=0.1)
            except queue.Empty:
                return "".join(out)
            if line is None:
                return "".join(out)
            out.append(line)

    def pid_cpu_seconds(self):
        with open(f"/proc/{self.proc.pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        ticks = os.sysconf("SC_CLK_TCK")
        return (int(fields[11]) + int(fields[12])) / ticks

    def interrupt(self, timeout=15):
        """Ctrl-C; returns (exit code, rest of the output)."""
        self.proc.send_signal(signal.SIGINT)
        try:
            self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.kill()
            return None, self.rest()
        time.sleep(0.2)
        return self.proc.returncode, self.rest()

    def kill(self):
        if self.proc.poll() is None:
            os.kill(self.proc.pid, signal.SIGKILL)
            self.proc.wait(timeout=10)
