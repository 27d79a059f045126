#!/usr/bin/env python3
"""The viewer's path editor driven as a person would: real mouse and key events through the X
server (xdotool) into the GLFW window under Xvfb, on the panel's buttons where the viewer says
it drew them ($ATMOGLOBE_UI_MAP, app/viewer/ui_map.hpp). Issue 15: add keys, save, delete, load,
play. Checks what the panel reports after each action, that the saved file is a path that
record accepts, and that playing moves the camera along the path to its end. Then issue 38's
model placed with a click on the globe (the Models section).

    tests/app/path_editor_xvfb.py ATMOGLOBE_BINARY   (needs $DISPLAY: scripts/test.sh's Xvfb)
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time


def fail(message):
    print(f"path_editor_xvfb: {message}", file=sys.stderr)
    sys.exit(1)


if len(sys.argv) != 2 or not os.environ.get("DISPLAY"):
    fail("expected the atmoglobe binary as the argument and a $DISPLAY")
if shutil.which("xdotool") is None:
    fail("xdotool not found (scripts/deps.sh installs it)")
atmo = os.path.abspath(sys.argv[1])
work = tempfile.mkdtemp(prefix="atmo_path_editor_")
ui = os.path.join(work, "ui.json")
saved = os.path.join(work, "made.json")
env = dict(os.environ, ATMOGLOBE_UI_MAP=ui)


def write_box(path):
    """A 20 km glTF box, its buffer inline (the Models section places it with a click)."""
    import base64, struct
    p = [(((i & 1) * 2 - 1) * 1e4, (i >> 1 & 1) * 2e4, ((i >> 2 & 1) * 2 - 1) * 1e4) for i in range(8)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    idx = [k for f in faces for k in (f[0], f[1], f[2], f[0], f[2], f[3])]
    b = b"".join(struct.pack("<3f", *v) for v in p) + b"".join(struct.pack("<H", i) for i in idx)
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
           "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
           "buffers": [{"byteLength": len(b),
                        "uri": "data:application/octet-stream;base64," + base64.b64encode(b).decode()}],
           "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 96},
                           {"buffer": 0, "byteOffset": 96, "byteLength": 72}],
           "accessors": [{"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3",
                          "min": [-1e4, 0, -1e4], "max": [1e4, 2e4, 1e4]},
                         {"bufferView": 1, "componentType": 5123, "count": 36, "type": "SCALAR"}]}
    with open(path, "w") as f:
        json.dump(doc, f)


box = os.path.join(work, "box.gltf")
write_box(box)
viewer = subprocess.Popen([atmo, "view", "--grid", "64x64x24", "--size", "1000x760",
                           "--model", box + "@-60,20,0"], env=env,
                          stdout=subprocess.DEVNULL, stderr=open(os.path.join(work, "view.log"), "w"))


def read_map():
    try:
        with open(ui) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def poll(what, test, seconds):
    """The first map for which test(map) holds within `seconds`, else None."""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if viewer.poll() is not None:
            fail(f"the viewer exited ({viewer.returncode}) while waiting for {what}: "
                 + open(os.path.join(work, "view.log")).read()[-400:])
        m = read_map()
        if m is not None and test(m):
            return m
        time.sleep(0.05)
    return None


def wait_for(what, test, seconds=180.0):
    """The first map for which test(map) holds; fails after `seconds`. Generous: ImGui takes a
    key's press and release one frame each, so typing a file name is ~100 frames, and a viewer
    built with the sanitizers (scripts/sanitize.sh) draws a few frames a second."""
    m = poll(what, test, seconds)
    if m is None:
        last = read_map() or {}
        fail(f"timed out waiting for {what}; the panel's state: {json.dumps(last.get('state'))}")
    return m


def path_state(m):
    return m.get("state", {}).get("path", {})


def xdo(*args):
    subprocess.run(["xdotool", *map(str, args)], check=True)


window = None


def click(name):
    m = wait_for(f"'{name}' on the panel", lambda m: name in m["items"])
    x0, y0, x1, y1 = m["items"][name]
    xdo("mousemove", "--window", window, int((x0 + x1) / 2), int((y0 + y1) / 2))
    time.sleep(0.15)
    xdo("click", 1)
    time.sleep(0.15)


def click_until(name, what, test, tries=5, seconds=30.0):
    """Clicks `name` until test(map) holds, as a person clicks again when nothing happened:
    under load (a sanitized viewer beside other work) a click can be lost as a key press can.
    Each try waits `seconds` (many frames even at a few a second) before clicking again."""
    for _ in range(tries):
        click(name)
        m = poll(what, test, seconds)
        if m is not None:
            return m
    last = read_map() or {}
    fail(f"{what}: clicked '{name}' {tries} times; the panel's state: {json.dumps(last.get('state'))}")


def type_into(field, text, holds):
    """Types `text` into the panel's text field `field` as a person would: click it, press
    backspace until it is empty, type, and look at what it holds (holds(map)); again if a key
    was lost (under load some are)."""
    for attempt in range(5):
        click(field)
        time.sleep(0.3)
        old = holds(read_map())
        xdo("key", "--delay", 60, "End", *(["BackSpace"] * len(old)))
        try_end = time.monotonic() + 20
        while time.monotonic() < try_end and holds(read_map()) != "":
            time.sleep(0.1)
        if holds(read_map()) != "":
            continue
        xdo("type", "--delay", 60, text)
        try_end = time.monotonic() + 60
        while time.monotonic() < try_end and holds(read_map()) != text:
            time.sleep(0.1)
        if holds(read_map()) == text:
            return
    fail(f"could not type into {field} in 5 tries; it holds {holds(read_map())!r}")


try:
    # The data opened (its sections are there) and the panel drawn the same way for 1 s.
    wait_for("the data's sections", lambda m: "header:Transfer function" in m["items"])
    settled, since = read_map(), time.monotonic()
    while time.monotonic() - since < 1.0:
        time.sleep(0.1)
        if read_map() != settled:
            settled, since = read_map(), time.monotonic()
    window = subprocess.run(["xdotool", "search", "--name", "^atmoglobe$"], check=True,
                            capture_output=True, text=True).stdout.split()[0]
    # Fold the sections open by default, so the Path section fits the window.
    for section in ["Data", "Transfer function", "Time", "View"]:
        click_until(f"header:{section}", f"{section} folded",
                    lambda m: m["state"].get(f"open:{section}") is False)
    click_until("header:Path", "the Path section",
                lambda m: m["state"].get("open:Path") is True and "Add key at this view" in m["items"])

    click_until("Add key at this view", "key 1", lambda m: path_state(m).get("keys") == 1)
    first = wait_for("key 1", lambda m: path_state(m).get("keys") == 1)["state"]["camera"]
    # Zoom in with the wheel over the globe (right of the panel), then the second key.
    xdo("mousemove", "--window", window, 800, 400)
    for _ in range(4):
        xdo("click", 4)
        time.sleep(0.1)
    wait_for("the camera to move", lambda m: m["state"]["camera"] != first)
    m = click_until("Add key at this view", "key 2", lambda m: path_state(m).get("keys") == 2)
    second = m["state"]["camera"]
    if not second[2] < first[2]:
        fail(f"the second key's range {second[2]} is not nearer than the first's {first[2]}")

    # Save: the file name typed into "Path file".
    type_into("Path file", saved, lambda m: path_state(m).get("file", ""))
    click_until("Save path", "saved", lambda m: path_state(m).get("message") == f"saved {saved}")
    cameras = os.path.join(work, "cameras.csv")
    r = subprocess.run([atmo, "record", saved, "--fps", "2", "--cameras", cameras],
                       capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"record refused the saved path: {r.stderr.strip()}")
    rows = open(cameras).read().strip().splitlines()
    if len(rows) != 1 + 7:  # header, frames at 0, 0.5, ... 3 s
        fail(f"the saved path's cameras have {len(rows) - 1} frames, expected 7")

    # Delete the first key, then load the file back: two keys again.
    click_until("key:1", "key 1 selected", lambda m: path_state(m).get("selected") == 1)
    click_until("Delete", "one key left", lambda m: path_state(m).get("keys") == 1)
    click_until("Load path", "loaded", lambda m: path_state(m).get("keys") == 2 and
                path_state(m).get("message") == f"loaded {saved}")

    # Play: the camera leaves the first key's view and the film runs to its end (3 s).
    click_until("Play path", "playing", lambda m: path_state(m).get("playing") is True or
                abs(path_state(m).get("film_time", 0) - 3.0) < 1e-6)
    wait_for("the end of the film", lambda m: path_state(m).get("playing") is False and
             abs(path_state(m).get("film_time", 0) - 3.0) < 1e-6)
    end = read_map()["state"]["camera"]
    if abs(end[2] - second[2]) > 1e-3 * second[2]:
        fail(f"at the film's end the camera's range is {end[2]}, expected the last key's {second[2]}")
    # H folds the panel away and opens it again (the globe clicked first, so that no panel
    # widget holds the keyboard).
    def press_h_until(what, folded):
        for _ in range(5):
            xdo("mousemove", "--window", window, 900, 300)
            time.sleep(0.15)
            xdo("click", 1)
            time.sleep(0.15)
            # Held over a few frames: the viewer polls the key once a frame.
            xdo("keydown", "--window", window, "h")
            time.sleep(1.0)
            xdo("keyup", "--window", window, "h")
            if poll(what, lambda m: m["state"].get("panel_folded") is folded, 30.0) is not None:
                return
        fail(f"{what}: pressed H 5 times; panel_folded is {read_map()['state'].get('panel_folded')}")
    press_h_until("the panel folded by H", True)
    press_h_until("the panel opened again by H", False)

    # Place the model with a click: armed in the Models section, then a click on the globe at
    # the data's centre puts it there (within a few pixels' ground: 0.2°).
    click_until("header:Path", "the Path section folded", lambda m: m["state"].get("open:Path") is False)
    click_until("header:Models", "the Models section",
                lambda m: m["state"].get("open:Models") is True and "Place with a click" in m["items"])
    click_until("Place with a click", "placing", lambda m: m["state"].get("placing_model") == 0)
    m = read_map()
    cx, cy = m["state"]["data_centre_px"]
    lon, lat = m["state"]["data_centre"]
    for _ in range(5):
        xdo("mousemove", "--window", window, int(round(cx)), int(round(cy)))
        time.sleep(0.15)
        xdo("click", 1)
        placed = poll("the model placed", lambda m: m["state"].get("placing_model") == -1, 30.0)
        if placed is not None:
            break
    else:
        fail("clicked the globe 5 times; the Models section still places")
    where = wait_for("the model's place", lambda m: m["state"].get("models", [[0, 0]])[0] != [-60, 20])
    mlon, mlat = where["state"]["models"][0]
    if abs(mlon - lon) > 0.2 or abs(mlat - lat) > 0.2:
        fail(f"the click at the data's centre ({lon:.3f}, {lat:.3f}) put the model at ({mlon:.3f}, {mlat:.3f})")
    click_until("header:Models", "the Models section folded", lambda m: m["state"].get("open:Models") is False)

    # Streamlines from the Wind section: traced on a worker around the view's target (8 x 8
    # seeds by default), then drawn; the section says how many.
    click_until("header:Wind", "the Wind section",
                lambda m: m["state"].get("open:Wind") is True and "Trace at the target" in m["items"])
    click_until("Trace at the target", "tracing", lambda m: m["state"].get("wind_status", "") != "")
    traced = wait_for("the lines traced", lambda m: m["state"].get("wind_status", "") not in
                      ("", "tracing..."), seconds=120.0)
    if traced["state"].get("lines", 0) != 64:
        fail(f"the Wind section traced {traced['state'].get('lines')} lines "
             f"({traced['state'].get('wind_status')!r}), expected 64")
    click_until("header:Wind", "the Wind section folded", lambda m: m["state"].get("open:Wind") is False)

    # A file of 2D fields only opened from the Data section's path box: no volume, its first
    # field drawn (the path box's first click used to make ImGui assert: it shared its ID with
    # the Path section's header).
    coads = "/usr/share/ferret-vis/data/coads_climatology.cdf"
    click_until("header:Data", "the Data section", lambda m: m["state"].get("open:Data") is True and
                "Data path" in m["items"])
    type_into("Data path", coads, lambda m: m["state"].get("data_path", ""))
    click_until("Open file", "the 2D field drawn", lambda m: m["state"].get("field") == "SST", seconds=60.0)
    message = read_map()["state"].get("data_message", "")
    if "2D fields only" not in message:
        fail(f"after opening {coads} the panel says {message!r}")
    print("path_editor_xvfb: added 2 keys, saved, deleted, loaded and played them through X input; "
          "H folded the panel and opened it; placed a model with a click; opened a file of 2D "
          "fields only from the Data section")
finally:
    viewer.terminate()
    try:
        viewer.wait(10)
    except subprocess.TimeoutExpired:
        viewer.kill()
    if os.environ.get("ATMO_KEEP") != "1":
        shutil.rmtree(work, ignore_errors=True)
