"""The course in a real browser: the built site, and the notebooks live in JupyterLab.

Usage::

    python tools/browser_check.py site [--site build/site]
    python tools/browser_check.py lab  [--notebooks notebooks/01_astar.ipynb ...]

``site`` serves the built site (``make site``) on 127.0.0.1 and opens every page in
headless Chromium (Debian's ``chromium`` and ``chromium-driver``, driven by selenium). Each
page must show no JavaScript error in the console, load nothing from outside 127.0.0.1,
render its math, play every animation (the frame changes after pressing Play), show a
figure for every widget cell, and contain no "[large output not stored" nor "Error
displaying widget" text.

``lab`` starts ``jupyter lab`` on a free 127.0.0.1 port (a token, no browser, a copy of
the notebooks), opens notebooks 01 and 03, runs all cells, moves one slider, presses one
animation's Play, and checks that the figures changed.

Screenshots go to ``build/browser/``. Exits 1 on the first failed page, after printing
what failed; prints the page count, the site's size and the slowest page's load time.
This is not collected by ``pytest tests/``: ``.ci/run`` calls it after ``make test``.
"""

from __future__ import annotations

import argparse
import functools
import hashlib
import http.server
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHOTS = ROOT / "build" / "browser"
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync",
                  "--window-size=1280,1000", "--disable-dev-shm-usage"]


class Failure(AssertionError):
    pass


def check(ok, message):
    if not ok:
        raise Failure(message)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def chromium(user_data_dir: str):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    for flag in CHROMIUM_FLAGS + [f"--user-data-dir={user_data_dir}"]:
        opts.add_argument(flag)
    binary = shutil.which("chromium") or shutil.which("chromium-browser")
    if binary:
        opts.binary_location = binary
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver_path = shutil.which("chromedriver")
    service = Service(executable_path=driver_path) if driver_path else Service()
    driver = webdriver.Chrome(options=opts, service=service)
    driver.set_page_load_timeout(60)
    return driver


def wait_for(driver, script, *args, timeout=20.0, every=0.1):
    """Poll ``script`` (JavaScript returning a value, given ``args`` as ``arguments``)
    until it is truthy; return it."""
    t_end = time.monotonic() + timeout
    while True:
        value = driver.execute_script(script, *args)
        if value or time.monotonic() > t_end:
            return value
        time.sleep(every)


def scroll_to(driver, element, block="center") -> None:
    """Bring ``element`` into view at once (the site's theme scrolls smoothly otherwise)."""
    driver.execute_script(
        f"arguments[0].scrollIntoView({{block: '{block}', behavior: 'instant'}});", element)


def console_errors(driver) -> list:
    return [e["message"] for e in driver.get_log("browser") if e["level"] == "SEVERE"]


def frame_of(driver, img) -> str:
    """A short digest of the image an animation shows now."""
    src = driver.execute_script("return arguments[0].src;", img) or ""
    return hashlib.sha1(src.encode()).hexdigest()[:10]


def check_animations(driver, page: str) -> int:
    from selenium.webdriver.common.by import By

    players = driver.find_elements(By.CSS_SELECTOR, "div.boss-animation")
    for k, player in enumerate(players):
        scroll_to(driver, player)
        img = player.find_element(By.TAG_NAME, "img")
        check(wait_for(driver, "return arguments[0].complete && arguments[0].naturalWidth > 0"
                       .replace("arguments[0]", f"document.querySelectorAll("
                                f"'div.boss-animation img')[{k}]")),
              f"{page}: animation {k + 1} shows no frame")
        before = frame_of(driver, img)
        slider = player.find_element(By.CSS_SELECTOR, "input.anim-slider")
        i0 = int(slider.get_attribute("value"))
        play = player.find_element(By.CSS_SELECTOR, "button[title='Play']")
        scroll_to(driver, play)
        time.sleep(0.2)
        play.click()
        t_end = time.monotonic() + 5
        while frame_of(driver, img) == before and time.monotonic() < t_end:
            time.sleep(0.1)
        after = frame_of(driver, img)
        i1 = int(slider.get_attribute("value"))
        player.find_element(By.CSS_SELECTOR, "button[title='Pause']").click()
        check(after != before and i1 != i0,
              f"{page}: animation {k + 1} did not move after Play (frame {i0} -> {i1})")
    return len(players)


def check_site_page(driver, base: str, page: Path, site: Path, expected_widgets: int) -> dict:
    from selenium.webdriver.common.by import By

    name = page.relative_to(site).as_posix()
    driver.get_log("browser")  # drop what an earlier page left
    t0 = time.perf_counter()
    driver.get(f"{base}/{name}")
    wait_for(driver, "return document.readyState === 'complete'")
    load_s = time.perf_counter() - t0
    has_math = driver.execute_script(
        "return document.querySelectorAll('.math, span.math, div.math').length")
    if has_math:
        done = wait_for(driver, "return window.MathJax && MathJax.Hub && "
                        "document.querySelectorAll('.MathJax, .MathJax_Display, "
                        ".MathJax_CHTML, .MathJax_SVG').length > 0 && "
                        "MathJax.Hub.queue.pending === 0 && !MathJax.Hub.queue.running",
                        timeout=30)
        check(done, f"{name}: {has_math} math elements, MathJax rendered none")
        check(not driver.find_elements(By.CSS_SELECTOR, ".MathJax_Error, merror"),
              f"{name}: MathJax reports an error")
    outside = driver.execute_script(
        "return performance.getEntriesByType('resource').map(e => e.name)"
        ".filter(n => !n.startsWith('http://127.0.0.1') && !n.startsWith('data:'))")
    check(not outside, f"{name}: loads from outside the site: {outside[:3]}")
    text = driver.execute_script("return document.body.innerText")
    for bad in ("[large output not stored", "Error displaying widget",
                "interactive(children="):
        check(bad not in text, f"{name}: the page shows {bad!r}")
    widgets = driver.execute_script(
        "return Array.from(document.querySelectorAll('div.boss-widget-static img'))"
        ".filter(i => i.complete && i.naturalWidth > 0).length")
    check(widgets >= expected_widgets,
          f"{name}: {expected_widgets} widget cells, {widgets} show a figure")
    n_anim = check_animations(driver, name)
    shot = SHOTS / "site" / (name.replace("/", "__").removesuffix(".html") + ".png")
    shot.parent.mkdir(parents=True, exist_ok=True)
    driver.execute_script("window.scrollTo(0, 0)")
    first = driver.find_elements(By.CSS_SELECTOR, "div.boss-animation, div.boss-widget-static")
    if first:
        scroll_to(driver, first[0], "start")
        driver.execute_script("window.scrollBy(0, -90)")   # below the theme's top bar
    driver.save_screenshot(str(shot))
    errors = console_errors(driver)
    check(not errors, f"{name}: JavaScript errors in the console: {errors[:3]}")
    return {"page": name, "load_s": load_s, "animations": n_anim, "widgets": widgets,
            "math": has_math}


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def widget_cells(nb_path: Path) -> int:
    nb = json.loads(nb_path.read_text(encoding="utf-8"))
    return sum(1 for c in nb["cells"] if c["cell_type"] == "code"
               for o in c.get("outputs", [])
               if "application/vnd.jupyter.widget-view+json" in o.get("data", {}))


def run_site(site: Path) -> int:
    check(site.is_dir(), f"{site}: no site here: run make site first")
    pages = sorted(site.rglob("*.html"))
    port = free_port()
    handler = functools.partial(QuietHandler, directory=str(site))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", port), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    results = []
    with tempfile.TemporaryDirectory() as profile:
        driver = chromium(profile)
        try:
            for page in pages:
                rel = page.relative_to(site)
                src = ROOT / rel.with_suffix(".ipynb")
                expected = widget_cells(src) if src.exists() else 0
                r = check_site_page(driver, f"http://127.0.0.1:{port}", page, site, expected)
                results.append(r)
                print(f"ok {r['page']}: {r['load_s']:.2f} s, {r['animations']} animations "
                      f"played, {r['widgets']} widget figures, {r['math']} math")
        except Failure as e:
            print(f"FAILED {e}", file=sys.stderr)
            print(f"site: {len(results)} passed, 1 failed")
            return 1
        finally:
            driver.quit()
            server.shutdown()
    size = sum(p.stat().st_size for p in site.rglob("*") if p.is_file())
    slow = max(results, key=lambda r: r["load_s"])
    print(f"site: {len(results)} pages, {size / 2**20:.1f} MB, "
          f"{sum(r['animations'] for r in results)} animations played, "
          f"{sum(r['widgets'] for r in results)} widget figures; slowest page "
          f"{slow['page']} loaded in {slow['load_s']:.2f} s; screenshots in {SHOTS / 'site'}")
    print(f"site: {len(results)} passed, 0 failed")
    return 0


def lab_run_all(driver, base: str, token: str, name: str) -> None:
    # a workspace of its own, reset: JupyterLab would otherwise restore the last layout and
    # open the previous notebook again while this one loads; the document then loads twice
    # and every cell of the run comes back untrusted (its widgets shown as the static
    # stand-in, as a reader without a kernel sees them)
    driver.get(f"{base}/lab/workspaces/check-{Path(name).stem}/tree/{name}"
               f"?reset&token={token}")
    check(wait_for(driver, "const w = window.jupyterapp && jupyterapp.shell.currentWidget;"
                   " return !!(w && w.context && w.context.path === arguments[0] &&"
                   " w.context.isReady && document.querySelector("
                   "'.jp-Notebook .jp-Cell') !== null && "
                   "document.querySelector('.jp-Notebook-ExecutionIndicator, "
                   ".jp-Toolbar-kernelStatus') !== null)", name, timeout=90),
          f"lab: {name} did not open")
    # wait for the kernel, then run all the cells
    wait_for(driver, "const w = jupyterapp.shell.currentWidget; return w && w.sessionContext "
             "&& w.sessionContext.session && w.sessionContext.session.kernel && "
             "w.sessionContext.session.kernel.status === 'idle'", timeout=90)
    driver.execute_script("jupyterapp.commands.execute('notebook:run-all-cells')")
    time.sleep(2)
    done = wait_for(driver, "const w = jupyterapp.shell.currentWidget; "
                    "const k = w.sessionContext.session.kernel; "
                    "const busy = Array.from(document.querySelectorAll("
                    "'.jp-InputArea-prompt')).some(p => p.textContent.includes('*')); "
                    "return k.status === 'idle' && !busy", timeout=240, every=1.0)
    check(done, f"lab: {name}: the cells did not finish within 4 minutes")
    errors = driver.execute_script(
        "return Array.from(document.querySelectorAll('.jp-OutputArea-output"
        "[data-mime-type=\"application/vnd.jupyter.stderr\"]')).map(e => e.innerText)"
        ".filter(t => t.includes('Error') || t.includes('Traceback'))")
    check(not errors, f"lab: {name}: a cell raised: {errors[:1]}")
    # a cell that ran is trusted, so its widget view (not the static stand-in) renders
    untrusted = driver.execute_script(
        "return jupyterapp.shell.currentWidget.content.widgets"
        ".filter(c => c.model.type === 'code' && !c.model.trusted).length;")
    check(untrusted == 0, f"lab: {name}: {untrusted} code cells are untrusted after the run")


def output_image(driver, widget) -> str:
    src = driver.execute_script(
        "const i = arguments[0].querySelector('.widget-output img, .jp-OutputArea img');"
        "return i ? i.src : '';", widget)
    return hashlib.sha1(src.encode()).hexdigest()[:10] if src else ""


def lab_check_widget(driver, name: str) -> None:
    """Move one slider of the notebook's first stepper: its figure must change."""
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    # only the notebook on screen (an earlier notebook's tab keeps its widgets in the
    # page); JupyterLab renders cells as they come into view, so scroll down until the
    # first stepper is there
    box = wait_for(driver, "const nb = jupyterapp.shell.currentWidget.content;"
                   " const k = nb.widgets.findIndex(c => c.model.type === 'code' &&"
                   "   c.model.sharedModel.getSource().includes('play='));"
                   " if (k < 0) return null;"
                   " if (nb.activeCellIndex !== k) { nb.activeCellIndex = k; }"
                   " if (nb.scrollToItem) { nb.scrollToItem(k, 'center'); }"
                   " const p = nb.widgets[k].node.querySelector('.widget-play');"
                   " return p ? p.closest('.widget-vbox') : null;", timeout=120, every=0.5)
    if not box:
        # say what the cell shows instead: its outputs' mime types and their first text
        seen = driver.execute_script(
            "const nb = jupyterapp.shell.currentWidget.content;"
            " const c = nb.widgets.find(c => c.model.type === 'code' &&"
            "   c.model.sharedModel.getSource().includes('play='));"
            " if (!c) return 'no cell';"
            " const outs = Array.from(c.node.querySelectorAll('.jp-OutputArea-output'));"
            " const model = c.model.outputs.toJSON().map(o => Object.keys(o.data || {}));"
            " const all = nb.widgets.filter(w => w.model.type === 'code')"
            "   .map(w => w.model.trusted ? '1' : '0').join('');"
            " return JSON.stringify({trusted: c.model.trusted, all: all, model: model,"
            "   shown: outs.map(o => [o.getAttribute('data-mime-type'),"
            "                         o.innerText.slice(0, 80)])});")
        print(f"lab: {name}: the stepper cell shows {seen}", file=sys.stderr)
    check(box, f"lab: {name}: no stepper widget rendered")
    scroll_to(driver, box)
    t_end = time.monotonic() + 30
    while not output_image(driver, box) and time.monotonic() < t_end:
        time.sleep(0.2)
    before = output_image(driver, box)
    check(before, f"lab: {name}: the stepper shows no figure")
    n_figures = driver.execute_script(
        "const c = arguments[0].closest('.jp-Cell');"
        "return c.querySelectorAll('.jp-OutputArea-child img').length;", box)
    check(n_figures == 1, f"lab: {name}: the widget cell shows {n_figures} figures, not 1")
    # the stepper's slider: the one beside the Play button
    row = driver.execute_script(
        "return arguments[0].querySelector('.widget-play').closest('.widget-hbox');", box)
    handle = row.find_element(By.CSS_SELECTOR, ".noUi-handle")
    scroll_to(driver, handle)
    time.sleep(0.5)
    # focus the handle from the page (noUiSlider handles take the keyboard); a mouse click
    # can land outside the viewport when JupyterLab scrolls the cell as it activates
    driver.execute_script("arguments[0].focus();", handle)
    if driver.execute_script("return document.activeElement !== arguments[0];", handle):
        ActionChains(driver).move_to_element(handle).click().perform()
    for _ in range(3):
        handle.send_keys(Keys.ARROW_LEFT)
        time.sleep(0.3)
    t_end = time.monotonic() + 30
    while output_image(driver, box) in (before, "") and time.monotonic() < t_end:
        time.sleep(0.3)
    after = output_image(driver, box)
    check(after and after != before, f"lab: {name}: moving the slider did not redraw")
    time.sleep(2.0)
    scroll_to(driver, box, "start")
    time.sleep(0.5)
    SHOTS.mkdir(parents=True, exist_ok=True)
    driver.save_screenshot(str(SHOTS / f"lab_{Path(name).stem}_widget.png"))


def lab_check_animation(driver, name: str) -> None:
    from selenium.webdriver.common.by import By

    players = driver.execute_script(
        "return Array.from(jupyterapp.shell.currentWidget.node"
        ".querySelectorAll('div.boss-animation'));")
    check(players, f"lab: {name}: no animation rendered")
    player = players[0]
    img = player.find_element(By.TAG_NAME, "img")
    button = player.find_element(By.CSS_SELECTOR, "button[title='Play']")
    # JupyterLab scrolls a tall output as its cell activates: scroll, let it settle, and
    # press again if the first click landed while the page moved
    for _attempt in range(4):
        scroll_to(driver, button)
        time.sleep(1.0)
        before = frame_of(driver, img)
        driver.execute_script("arguments[0].click();", button)
        t_end = time.monotonic() + 4
        while frame_of(driver, img) == before and time.monotonic() < t_end:
            time.sleep(0.1)
        if frame_of(driver, img) != before:
            time.sleep(1.0)
            scroll_to(driver, player, "start")
            time.sleep(0.5)
            driver.save_screenshot(str(SHOTS / f"lab_{Path(name).stem}_animation.png"))
            driver.execute_script(
                "arguments[0].querySelector(\"button[title='Pause']\").click();", player)
            return
    raise Failure(f"lab: {name}: the animation did not move after 4 presses of Play")


def run_lab(notebooks: list) -> int:
    port = free_port()
    token = hashlib.sha1(os.urandom(16)).hexdigest()
    work = Path(tempfile.mkdtemp(prefix="boss_lab_"))
    for nb in notebooks:
        shutil.copy(ROOT / nb, work / Path(nb).name)
    env = dict(os.environ)
    env.pop("MPLBACKEND", None)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    env["JUPYTER_CONFIG_DIR"] = str(work / ".jupyter")
    # no "get notified about Jupyter news?" pop-up over the notebook
    settings = work / ".lab-settings" / "@jupyterlab" / "apputils-extension"
    settings.mkdir(parents=True)
    (settings / "notification.jupyterlab-settings").write_text('{"fetchNews": "false"}')
    env["JUPYTERLAB_SETTINGS_DIR"] = str(work / ".lab-settings")
    cmd = [sys.executable, "-m", "jupyterlab", "--no-browser", f"--port={port}",
           "--ip=127.0.0.1", f"--IdentityProvider.token={token}",
           f"--ServerApp.root_dir={work}", "--LabApp.expose_app_in_browser=True",
           "--ServerApp.disable_check_xsrf=True"]
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        cmd.append("--allow-root")
    log = open(work / "lab.log", "w")
    lab = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, cwd=work)
    profile = tempfile.mkdtemp(prefix="boss_chromium_")
    driver = None
    passed = 0
    try:
        t_end = time.monotonic() + 60
        while time.monotonic() < t_end:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                time.sleep(0.5)
        driver = chromium(profile)
        base = f"http://127.0.0.1:{port}"
        for nb in notebooks:
            name = Path(nb).name
            t0 = time.perf_counter()
            lab_run_all(driver, base, token, name)
            lab_check_widget(driver, name)
            lab_check_animation(driver, name)
            print(f"ok lab {name}: ran all cells, slider redrew, animation played "
                  f"({time.perf_counter() - t0:.0f} s)")
            passed += 1
            driver.execute_script("jupyterapp.commands.execute('kernelmenu:shutdown')")
            time.sleep(1.0)  # then close it: the next notebook is alone on the page
            driver.execute_script("jupyterapp.commands.execute('application:close-all')")
            driver.execute_script("jupyterapp.commands.execute('docmanager:save')")
    except Exception as e:
        if driver is not None:
            SHOTS.mkdir(parents=True, exist_ok=True)
            driver.save_screenshot(str(SHOTS / "lab_failure.png"))
        if not isinstance(e, Failure):
            raise
        print(f"FAILED {e} (server log: {work / 'lab.log'})", file=sys.stderr)
        print(f"lab: {passed} passed, 1 failed")
        return 1
    finally:
        if driver is not None:
            driver.quit()
        lab.terminate()
        try:
            lab.wait(timeout=20)
        except subprocess.TimeoutExpired:
            lab.kill()
        log.close()
        shutil.rmtree(profile, ignore_errors=True)
    print(f"lab: {passed} passed, 0 failed")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="check the course in headless Chromium")
    sub = ap.add_subparsers(dest="what", required=True)
    s = sub.add_parser("site", help="every page of the built site")
    s.add_argument("--site", default=str(ROOT / "build" / "site"))
    lab = sub.add_parser("lab", help="notebooks live in JupyterLab")
    lab.add_argument("--notebooks", nargs="+",
                     default=["notebooks/01_astar.ipynb", "notebooks/03_dstar_lite.ipynb"])
    args = ap.parse_args(argv)
    if args.what == "site":
        return run_site(Path(args.site))
    return run_lab(args.notebooks)


if __name__ == "__main__":
    sys.exit(main())
