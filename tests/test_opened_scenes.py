"""Scenes a page opens from its own files (server/uploads.py): a scene file or a zip with its
meshes, capped in size, loaded with the loader's limits (every file of the hostile-input
corpus refused with the loader's own message, the server unharmed), confined to its folder,
unlisted, and opened only from the loopback unless the server allows all."""
from __future__ import annotations

import io
import json
import zipfile
from pathlib import Path

import pytest
from starlette.testclient import TestClient

from renderer import SceneError, load_scene
from server.app import create_app

from tests.test_server import Page, SMALL

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")
ROOT = Path(__file__).resolve().parents[1]
CORPUS = ROOT / "tests" / "corpus"
CBOX = (ROOT / "scenes" / "cbox.xml").read_bytes()
OBJ_SCENE = b"""<scene version="3.0.0">
  <sensor type="perspective"><float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="32"/></film></sensor>
  <shape type="obj"><string name="filename" value="meshes/tri.obj"/><bsdf type="diffuse"/></shape>
  <emitter type="constant"/>
</scene>"""
TRI = b"v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n"


def opened(client, name, data):
    return client.post(f"/api/scenes/open?filename={name}", content=data,
                       headers={"Content-Type": "application/octet-stream"})


def zipped(files):
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as z:
        for name, data in files.items():
            z.writestr(name, data)
    return buf.getvalue()


@pytest.fixture
def client():
    with TestClient(create_app(max_renders=4, max_resolution=128, render_threads=1, scene_uploads="all",
                               max_upload_mib=1)) as c:
        yield c


def test_a_scene_file_and_a_zip_open_render_and_stay_unlisted(client):
    r = opened(client, "../my box.xml", CBOX)
    assert r.status_code == 200, r.text
    entry = r.json()
    assert entry["name"].startswith("upload-") and entry["title"] == "Cornell box"
    assert {p["name"] for p in entry["parameters"]} == {"left", "right"} and not entry["has_reference"]
    z = opened(client, "tri.zip", zipped({"scene/tri.xml": OBJ_SCENE, "scene/meshes/tri.obj": TRI}))
    assert z.status_code == 200, z.text
    assert z.json()["title"] == "tri"
    names = [s["name"] for s in client.get("/api/scenes").json()["scenes"]]
    assert entry["name"] not in names and z.json()["name"] not in names          # no other page lists them
    assert client.get(f"/api/scenes/opened/{entry['name']}").json()["name"] == entry["name"]
    assert client.get("/api/scenes/opened/upload-0000000000000000").status_code == 404
    with client.websocket_connect("/ws") as ws:
        page = Page(ws)
        assert page.welcome["can_open"] and entry["name"] not in [s["name"] for s in page.welcome["scenes"]]
        page.send({"type": "set_pane", "pane": 0, "scene": z.json()["name"], "target_spp": 2, "settings": SMALL})
        page.wait_frame(buffer="mean", timeout=60)


def test_every_hostile_corpus_file_is_refused_with_the_loader_s_message(client):
    files = sorted(p for p in CORPUS.glob("*.xml"))
    assert len(files) > 100
    for path in files:
        try:
            load_scene(path)
            continue                        # (a file that loads with a warning only)
        except SceneError as e:
            expected = e.message
        except Exception:
            continue
        data = path.read_bytes()
        r = opened(client, path.name, data)
        if len(data) > 1 << 20:
            assert r.status_code == 413, path.name
            continue
        assert r.status_code == 400, (path.name, r.status_code, r.text)
        detail = r.json()["detail"]
        assert detail.startswith(path.name), detail          # the file's own name, not the server's folder
        # the loader's message (a file it names lives beside the corpus, not in the zip's folder)
        assert expected[:40] in detail or "outside the scene's own folder" in detail \
            or "not found" in detail, (path.name, detail, expected)
    assert client.get("/api/status").status_code == 200


def test_a_scene_may_not_read_outside_its_folder_nor_a_zip_unpack_there(client):
    for target in ("/etc/passwd", "../../../etc/passwd"):
        xml = OBJ_SCENE.replace(b"meshes/tri.obj", target.encode())
        r = opened(client, "out.xml", xml)
        assert r.status_code == 400 and "outside the scene's own folder" in r.json()["detail"], r.text
    include = b'<scene version="3.0.0"><include filename="/etc/hostname"/></scene>'
    assert "outside" in opened(client, "inc.xml", include).json()["detail"]
    r = opened(client, "evil.zip", zipped({"a.xml": CBOX, "../evil.txt": b"x"}))
    assert r.status_code == 400 and "outside its folder" in r.json()["detail"]
    assert opened(client, "none.zip", zipped({"readme.txt": b"x"})).json()["detail"].startswith("the zip holds no scene")
    assert opened(client, "bad.zip", b"PK\x03\x04 not really").status_code == 400
    bomb = zipped({"s.xml": CBOX, "big.bin": b"\0" * (9 << 20)})          # 9 MiB of zeros in a few KiB
    assert opened(client, "bomb.zip", bomb).status_code == 413
    assert opened(client, "big.xml", b" " * (2 << 20)).status_code == 413
    assert opened(client, "scene.txt", CBOX).status_code == 400


def test_by_default_only_pages_on_the_server_s_machine_open_scenes():
    with TestClient(create_app(render_threads=1)) as c:          # the test client is not the loopback
        r = opened(c, "a.xml", CBOX)
        assert r.status_code == 403 and "own machine" in r.json()["detail"]
        with c.websocket_connect("/ws") as ws:
            assert Page(ws).welcome["can_open"] is False
    with TestClient(create_app(render_threads=1), client=("127.0.0.1", 5000)) as c:
        assert opened(c, "a.xml", CBOX).status_code == 200
        r = c.post("/api/scenes/open?filename=a.xml", content=CBOX, headers={"Origin": "http://evil.example"})
        assert r.status_code == 403
    with TestClient(create_app(render_threads=1, scene_uploads="none"), client=("127.0.0.1", 5000)) as c:
        assert opened(c, "a.xml", CBOX).status_code == 403
