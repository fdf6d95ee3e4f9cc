"""snell.distributed.SceneBundle follows the loader's file lookup (Mitsuba 3.9's rules, see
docs/scene-format.md): every file the loader reads is in the bundle, from the folder the loader reads
it from, and nothing the loader would not read.

Checked on the public Mitsuba scenes of ../shared/real-scenes (``<path>`` folders, fragments included
from other folders) by loading each bundle in a fresh folder and rendering the same bits as the
original, and on a constructed scene whose decoys (same file names in the folders the rules must not
search) would change the image if the wrong one were bundled.
"""

from __future__ import annotations

import shlex
from pathlib import Path

import numpy as np
import pytest

import snell
import snell.distributed as sd

REAL = Path(__file__).resolve().parents[3] / "shared" / "real-scenes"


def same_bits(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and np.array_equal(a.view(np.uint32), b.view(np.uint32))


def real_scenes():
    if not REAL.is_dir():
        pytest.fail(f"{REAL} is missing: the real-scene tests need ../shared/real-scenes")
    rows = []
    for line in (REAL / "manifest.tsv").read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        name, rel, *rest = line.split("\t")
        args = shlex.split(rest[0]) if rest and rest[0] else []
        defines = dict(a.split("=", 1) for a in args if a != "-D")
        rows.append((name, REAL / rel, defines))
    return rows


def tiny_render(scene) -> np.ndarray:
    """One sample of a 16×16 window at the film's centre (enough to read every mesh and texture)."""
    w, h = scene.width, scene.height
    x0, y0 = max(0, w // 2 - 8), max(0, h // 2 - 8)
    return snell.render(scene, spp=1, seed=3, crop=(x0, y0, min(w, x0 + 16), min(h, y0 + 16)))


@pytest.mark.parametrize("name,path,defines", real_scenes(), ids=[r[0] for r in real_scenes()])
def test_a_bundled_real_scene_loads_and_renders_the_same_bits(name, path, defines, tmp_path):
    try:
        original = snell.load_scene(path, **defines)
    except snell.SceneError as e:
        # A scene snell cannot load yet must fail the same way from its bundle (not on a missing file).
        bundle = sd.SceneBundle.read(path, defines)
        moved = bundle.materialise(tmp_path / "bundle")
        with pytest.raises(snell.SceneError) as again:
            snell.load_scene(moved, **defines)
        assert "not supported yet" in str(e) and "not supported yet" in str(again.value), (e, again.value)
        return
    bundle = sd.SceneBundle.read(path, defines)
    moved = bundle.materialise(tmp_path / "bundle")
    assert same_bits(tiny_render(original), tiny_render(snell.load_scene(moved, **defines)))


SCENE = """<scene version="3.0.0">
  <path value="assets"/>
  <sensor type="perspective">
    <float name="fov" value="50"/>
    <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="12"/><integer name="height" value="12"/></film>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
  <include filename="parts/part.xml"/>
</scene>
"""

# In parts/: an include resolves relative to the including file first, a mesh against the main
# scene's folder and its <path> folders (not the fragment's folder).
PART = """<scene version="3.0.0">
  <include filename="material.xml"/>
  <shape type="obj"><string name="filename" value="quad.obj"/><ref id="m"/></shape>
</scene>
"""


def material(rgb: str) -> str:
    return f'<scene version="3.0.0"><bsdf type="diffuse" id="m"><rgb name="reflectance" value="{rgb}"/></bsdf></scene>'


def quad(size: float) -> str:
    s = size
    return f"v {-s} {-s} 0\nv {s} {-s} 0\nv {s} {s} 0\nv {-s} {s} 0\nf 1 2 3 4\n"


def test_the_bundle_takes_each_file_from_the_folder_the_loader_reads(tmp_path):
    root = tmp_path / "scene"
    (root / "assets").mkdir(parents=True)
    (root / "parts").mkdir()
    (root / "scene.xml").write_text(SCENE)
    (root / "parts" / "part.xml").write_text(PART)
    (root / "parts" / "material.xml").write_text(material("0.2, 0.4, 0.8"))  # the one read
    (root / "material.xml").write_text(material("0.9, 0.1, 0.1"))  # decoy: main folder
    (root / "assets" / "quad.obj").write_text(quad(1.0))  # the one read (a <path> folder)
    (root / "parts" / "quad.obj").write_text(quad(0.3))  # decoy: the fragment's folder

    bundle = sd.SceneBundle.read(root / "scene.xml")
    files = {k for k in bundle.files if not k.endswith("/")}  # "x/" entries are <path> folders
    assert files == {"scene.xml", "parts/part.xml", "parts/material.xml", "assets/quad.obj"}

    original = snell.render(snell.load_scene(root / "scene.xml"), spp=2, seed=1)
    moved = bundle.materialise(tmp_path / "elsewhere")
    assert same_bits(original, snell.render(snell.load_scene(moved), spp=2, seed=1))
    # The decoys would show: with them swapped in, the image changes.
    (root / "parts" / "material.xml").write_text(material("0.9, 0.1, 0.1"))
    assert not same_bits(original, snell.render(snell.load_scene(root / "scene.xml"), spp=2, seed=1))
