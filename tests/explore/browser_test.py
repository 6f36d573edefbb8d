#!/usr/bin/env python3
"""The explorer in a real browser (Debian's Chromium through chromedriver and Selenium): open the
page with the token and wait for the first frame, drag on the canvas and check that the camera
moved, toggle a planner, move the replay slider, click a path to select its planner, orbit with one
finger and pinch-zoom with two (Chrome DevTools touch events), save the scene, render the saved script with
`voxbench scene` and compare it with what the page shows (golden-image tolerance), and keep a
screenshot of the page for the log. The test starts and stops its server and browser by pid.
Usage: browser_test.py VOXBENCH_BINARY RESULTS_DB OUT_DIR"""
import base64
import glob
import io
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, summary  # noqa: E402
from images import GOLDEN, compare  # noqa: E402
from server_harness import ExploreServer  # noqa: E402

from PIL import Image  # noqa: E402
from selenium import webdriver  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.action_chains import ActionChains  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402

CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--window-size=1200,800"]


def wait_for(driver, script, timeout=60, what=""):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = driver.execute_script(script)
        if value:
            return value
        time.sleep(0.1)
    raise TimeoutError(f"waited {timeout} s for {what or script}")


def children_of(pid):
    out = []
    for stat in glob.glob("/proc/[0-9]*/stat"):
        try:
            with open(stat) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            if int(fields[1]) == pid:
                out.append(int(stat.split("/")[2]))
        except (OSError, ValueError, IndexError):
            pass
    return out


def stop_browser(driver, service):
    pid = service.process.pid if service.process else None
    try:
        driver.quit()
    except Exception:  # noqa: BLE001 - the browser may be gone already
        pass
    if pid is None:
        return
    for child in children_of(pid):
        try:
            os.kill(child, signal.SIGKILL)
        except OSError:
            pass
    if service.process.poll() is None:
        os.kill(pid, signal.SIGKILL)


def settled_header(driver, what):
    """The sharp frame the view settled in (a save, say, sends no frame: its seq is not waited for)."""
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        frames = wait_for(driver, "return vb.header && vb.header.kind === 'sharp' && vb.frames;", 60, what)
        time.sleep(0.4)
        h = driver.execute_script(f"return vb.frames === {frames} && vb.header;")
        if h:
            return h
    raise TimeoutError(f"waited 60 s for {what}")


def click_canvas_at(driver, canvas, x, y):
    """A click at frame pixel (x, y): the canvas's CSS pixels are the frame's."""
    ox, oy = int(x - canvas.size["width"] / 2), int(y - canvas.size["height"] / 2)
    ActionChains(driver).move_to_element_with_offset(canvas, ox, oy).pause(0.1).click().perform()


def pick_a_path(driver, canvas):
    """Clicking a drawn path selects its planner (Trial/Selected); clicking next to none clears it."""
    for box in driver.find_elements(By.CSS_SELECTOR, "#planners input"):
        if not box.is_selected():
            box.click()  # every planner's path drawn: they differ somewhere
    wait_for(driver, "return [...document.querySelectorAll('#planners input')].every((b) => "
             "vb.header.values[b.dataset.path] === true);", 30, "every planner shown")
    h = settled_header(driver, "a frame before the pick")
    paths = h.get("paths", {})
    check("the frames tell where the drawn paths are", len(paths) >= 1, paths)
    if not paths:
        return
    planner, (x, y) = sorted(paths.items())[0]
    print(f"        clicking {planner}'s path at {x}, {y}", flush=True)
    check("no planner is selected before the click", h["selected"] != planner, h["selected"])
    click_canvas_at(driver, canvas, x, y)
    picked = wait_for(driver, f"const h = vb.header; return h && h.seq >= vb.seq && h.selected === '{planner}' && h;",
                      30, "the picked planner")
    check(f"clicking the {planner} path selects its planner", picked["selected"] == planner, picked["selected"])
    status = driver.find_element(By.ID, "status").text
    check("the status line names the selected planner", planner in status, status)


def touch_event(driver, kind, points):
    driver.execute_cdp_cmd("Input.dispatchTouchEvent", {
        "type": kind, "touchPoints": [{"x": x, "y": y, "id": i} for i, (x, y) in enumerate(points)]})


def touch(driver, canvas):
    """One finger orbits, two fingers pinching apart zoom in (Chrome DevTools touch events)."""
    rect = driver.execute_script("const r = document.getElementById('canvas').getBoundingClientRect();"
                                 "return [r.left, r.top, r.width, r.height];")
    cx, cy = rect[0] + rect[2] * 0.55, rect[1] + rect[3] * 0.45
    h = settled_header(driver, "a frame before the touch")
    yaw0 = h["values"]["View/Camera/Yaw"]
    touch_event(driver, "touchStart", [(cx, cy)])
    for i in range(1, 9):
        touch_event(driver, "touchMove", [(cx + 12 * i, cy)])
        time.sleep(0.03)
    touch_event(driver, "touchEnd", [])
    h = wait_for(driver, f"const h = vb.header; return h && h.seq >= vb.seq && h.values['View/Camera/Yaw'] !== {yaw0} && h;",
                 30, "the one-finger orbit")
    check("a one-finger touch drag orbits the camera", abs(h["values"]["View/Camera/Yaw"] - yaw0) > 5,
          (yaw0, h["values"]["View/Camera/Yaw"]))
    h = settled_header(driver, "a frame before the pinch")
    d0 = h["values"]["View/Camera/Distance"]
    touch_event(driver, "touchStart", [(cx - 20, cy), (cx + 20, cy)])
    for i in range(1, 9):
        touch_event(driver, "touchMove", [(cx - 20 - 10 * i, cy), (cx + 20 + 10 * i, cy)])
        time.sleep(0.03)
    touch_event(driver, "touchEnd", [])
    h = wait_for(driver, f"const h = vb.header; return h && h.seq >= vb.seq && h.values['View/Camera/Distance'] !== {d0} && h;",
                 30, "the pinch")
    d1 = h["values"]["View/Camera/Distance"]
    check("pinching two fingers apart zooms in", 0 < d1 and (d0 == 0 or d1 < d0), (d0, d1))


def main():
    binary, db, out = sys.argv[1], os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    scenes = os.path.join(out, "scenes")
    downloads = os.path.join(out, "downloads")
    os.makedirs(downloads)
    profile = tempfile.mkdtemp(prefix="voxbench-chromium-")
    srv = ExploreServer(binary, [db, "--scenes", scenes])
    print(f"        server: {srv.output[0].strip()}")
    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for flag in CHROMIUM_FLAGS + [f"--user-data-dir={profile}"]:
        options.add_argument(flag)
    options.add_experimental_option("prefs", {"download.default_directory": downloads,
                                              "download.prompt_for_download": False})
    service = Service("/usr/bin/chromedriver")
    driver = webdriver.Chrome(service=service, options=options)
    try:
        driver.set_page_load_timeout(30)
        driver.set_script_timeout(30)
        driver.execute_cdp_cmd("Page.setDownloadBehavior", {"behavior": "allow", "downloadPath": downloads})
        driver.get(srv.url)
        wait_for(driver, "return window.vb && vb.frames > 0", 90, "the first frame")
        check("the page shows a first frame", True)
        first = wait_for(driver, "return vb.header && vb.header.kind === 'sharp' && vb.header", 60, "a sharp frame")
        check("the view settles into a sharp frame", first["format"] == "png")

        canvas = driver.find_element(By.ID, "canvas")
        yaw0, eye0 = first["values"]["View/Camera/Yaw"], first["eye"]
        chain = ActionChains(driver).move_to_element(canvas).click_and_hold()
        for _ in range(8):
            chain = chain.move_by_offset(15, 4).pause(0.05)
        chain.release().perform()
        moved = wait_for(driver, f"""const h = vb.header;
            return h && h.seq >= vb.seq && h.values['View/Camera/Yaw'] !== {yaw0} && h;""", 60, "the drag's frame")
        check("dragging the canvas orbits the camera", moved["values"]["View/Camera/Yaw"] != yaw0 and moved["eye"] != eye0,
              (yaw0, moved["values"]["View/Camera/Yaw"]))

        box = driver.find_element(By.CSS_SELECTOR, "#planners input")
        path = box.get_attribute("data-path")
        box.click()
        off = wait_for(driver, f"const h = vb.header; return h && h.values['{path}'] === false && h;", 60, "the toggle")
        check(f"unticking {path} hides it", off["values"][path] is False)

        slider = driver.find_element(By.ID, "timeline")
        width = slider.size["width"]
        ActionChains(driver).move_to_element_with_offset(slider, int(-width / 2 + width * 0.3), 0).click().perform()
        t = wait_for(driver, "const h = vb.header; return h && h.values['Replay/Time'] < 0.6 && h.values['Replay/Time'];",
                     60, "the replay time")
        check("the replay slider moves the replay time", 0.1 < t < 0.5, t)
        ActionChains(driver).move_to_element(driver.find_element(By.ID, "save")).perform()

        settled = wait_for(driver, "const h = vb.header; return h && h.kind === 'sharp' && h.seq >= vb.seq && h;",
                           60, "the settled frame")
        shown = driver.execute_script("return document.getElementById('canvas').toDataURL('image/png');")
        view_png = os.path.join(out, "browser_view.png")
        with open(view_png, "wb") as f:
            f.write(base64.b64decode(shown.split(",", 1)[1]))

        driver.find_element(By.ID, "save").click()
        scene = wait_for(driver, "return vb.scenes.length > 0 && vb.scenes[0];", 30, "the saved scene")
        check("Save scene writes the script under --scenes", scene.get("path", "").startswith(scenes) and
              os.path.exists(scene["path"]), scene.get("path"))
        deadline = time.monotonic() + 15
        while time.monotonic() < deadline and not glob.glob(os.path.join(downloads, "*.yaml")):
            time.sleep(0.2)
        check("Save scene also downloads the script", bool(glob.glob(os.path.join(downloads, "*.yaml"))))
        page_png = os.path.join(out, "page.png")
        driver.save_screenshot(page_png)
        print(f"        screenshot of the page: {page_png}")

        r = subprocess.run([binary, "scene", scene["path"], "--out", out], capture_output=True, text=True,
                           timeout=120)
        check("voxbench scene renders the saved script", r.returncode == 0, r.stdout + r.stderr)
        rendered = os.path.join(out, scene["name"].replace(".yaml", ".png"))
        if r.returncode == 0 and os.path.exists(rendered):
            a, b = Image.open(view_png), Image.open(rendered)
            check("the page and the re-render have one size", a.size == b.size, (a.size, b.size))
            if a.size == b.size:
                frac, mean = compare(a, b)
                print(f"        page vs voxbench scene: {frac * 100:.3f}% pixels differ, mean {mean:.3f}")
                check("the saved scene re-renders the page's picture (golden tolerance)",
                      frac <= GOLDEN[1] and mean <= GOLDEN[2], (frac, mean))
        check("the page's frames reflect its events (seq)", settled["seq"] >= 1)
        pick_a_path(driver, canvas)
        touch(driver, canvas)
    finally:
        stop_browser(driver, service)
        code, _ = srv.interrupt()
        shutil.rmtree(profile, ignore_errors=True)
    check("the server stops cleanly", code == 0, code)
    return summary()


if __name__ == "__main__":
    sys.exit(main())
