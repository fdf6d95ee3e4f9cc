"""Rendering one frame, or the frames of an animation, across a Ray cluster.

A frame is cut into crop windows (``tiles``) × sample ranges (``sample_batches``); each piece is a Ray
task that calls the native renderer and returns its *partial film*: the fixed-point per-pixel sums and
counts, as bytes. The driver merges the partial films with the renderer's exact ``Film::merge``.
Because every pixel sample is seeded by (seed, pixel, sample index) and the film sums in fixed point,
the merged image is bit-identical to :func:`snell.render` of the same scene, spp and seed, for any
split, any number of machines and any order in which tasks finish, retried tasks included.

The scene file and every file it references (meshes, textures, included XML) are read by the driver
into a :class:`SceneBundle`, put once into Ray's object store, and written by each worker process into a
private temporary directory before loading: workers need no shared file system.

``address=None`` joins the Ray instance this process is already connected to, else a running cluster
found the usual Ray way (``RAY_ADDRESS``, or one started with ``ray start`` on this machine), else
starts a local one. ``address="auto"`` requires a running cluster; ``"ray://host:10001"`` or
``"host:6379"`` name one. See ``docs/distributed.md``.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import socket
import sys
import tempfile
import xml.etree.ElementTree as ET
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence


from . import _native
from ._render import _defines

__all__ = [
    "ClusterUnavailable",
    "SceneBundle",
    "render",
    "render_frames",
    "split_frame",
]


class ClusterUnavailable(ConnectionError):
    """The Ray cluster could not be reached (or started)."""


# --------------------------------------------------------------------------------------------------
# The scene and its assets as bytes.

_PARAM = re.compile(r"\$([A-Za-z_][A-Za-z0-9_]*)")


def _substitute(text: str, params: Mapping[str, str]) -> str:
    return _PARAM.sub(lambda m: params.get(m.group(1), m.group(0)), text)


def _lookup(dirs: Sequence[Path], value: str) -> Path | None:
    """The first ``dirs`` entry holding ``value`` (Mitsuba's FileResolver), or None."""
    if len(value) > 4096 or "\n" in value:
        return None
    p = Path(value)
    try:
        if p.is_absolute():
            return p if p.exists() else None
        for d in dirs:
            if (d / p).exists():
                return d / p
    except OSError:
        return None
    return None


def _read_xml(
    xml_path: Path,
    defines: Mapping[str, str],
    params: dict,
    parent_dirs: Sequence[Path],
    seen: set[Path],
    folders: set[Path],
    plugin_names: list[str],
    absolute: set[Path],
    depth: int = 0,
) -> list[Path]:
    """Reads one XML file with the file-lookup rules of Mitsuba 3.9 (and snell's loader, see
    ``docs/scene-format.md``): the file's folder list is its includer's list with its own folder in
    front; each ``<path>`` directly in its ``<scene>`` puts a folder in front from then on; includes and
    spectrum files resolve where they stand with that list. Every other attribute value is collected
    in ``plugin_names``: plugin files (meshes, textures) resolve later with the main file's list.
    Files and folders named by absolute paths go into ``absolute`` too. Returns the file's final
    folder list."""
    dirs = [xml_path.parent] + [d for d in parent_dirs if d != xml_path.parent]
    if xml_path in seen or depth > 16:
        return dirs
    seen.add(xml_path)
    try:
        root = ET.parse(xml_path).getroot()
    except (ET.ParseError, OSError):
        return dirs  # the loader reports it, with file:line:column, when the scene is loaded
    for e in root.iter("default"):
        name = e.get("name")
        if name is not None and name not in params:
            params[name] = e.get("value", "")
    top = {id(c) for c in root}
    for e in root.iter():
        if e.tag == "path" and id(e) in top:
            value = _substitute(e.get("value", ""), params).strip()
            found = _lookup(dirs, value)
            if found is not None and found.is_dir():
                found = found.resolve()
                folders.add(found)
                if Path(value).is_absolute():
                    absolute.add(found)
                dirs = [found] + [d for d in dirs if d != found]
            continue
        if e.tag == "include":
            value = _substitute(e.get("filename", ""), params).strip()
            found = _lookup(dirs, value)
            if found is not None and found.is_file():
                if Path(value).is_absolute():
                    absolute.add(found.resolve())
                _read_xml(found.resolve(), defines, params, dirs, seen, folders, plugin_names,
                          absolute, depth + 1)
            continue
        if e.tag == "spectrum" and e.get("filename"):
            value = _substitute(e.get("filename", ""), params).strip()
            found = _lookup(dirs, value)
            if found is not None and found.is_file():
                seen.add(found.resolve())
                if Path(value).is_absolute():
                    absolute.add(found.resolve())
            continue
        for key, value in e.attrib.items():
            if key in ("name", "type", "id", "version") or not value or "\n" in value:
                continue
            plugin_names.append(_substitute(value, params).strip())
    return dirs


def _referenced_files(
    xml_path: Path,
    defines: Mapping[str, str],
    seen: set[Path],
    folders: set[Path] | None = None,
    absolute: set[Path] | None = None,
) -> None:
    """Adds to ``seen`` the scene file and every file it references after ``$name`` substitution:
    included XML files, spectrum files, and plugin files (meshes, textures, environment maps), each
    looked up as snell's loader and Mitsuba 3 look it up; ``folders`` gets the ``<path>`` folders and
    ``absolute`` the files and folders named by absolute paths."""
    params = dict(defines)
    plugin_names: list[str] = []
    folders = set() if folders is None else folders
    absolute = set() if absolute is None else absolute
    main_dirs = _read_xml(xml_path.resolve(), defines, params, [], seen, folders, plugin_names,
                          absolute)
    for value in plugin_names:
        found = _lookup(main_dirs, value)
        if found is not None and found.is_file():
            seen.add(found.resolve())
            if Path(value).is_absolute():
                absolute.add(found.resolve())


@dataclass(frozen=True)
class SceneBundle:
    """A scene file and the files it references, as bytes, with their layout relative to a common root.

    Build it with :meth:`SceneBundle.read`; workers call :meth:`materialise`. The bundle is what reaches
    the workers, so once read, the scene folder may be moved or deleted.
    """

    scene: str
    """The scene file's path relative to the bundle root."""
    files: Mapping[str, bytes] = field(repr=False)
    """Relative path (``/``-separated) → content, the scene file included; a path ending in ``/`` is a
    folder (a ``<path>`` folder that must exist). Files and folders the scene names by absolute paths
    are under ``__abs__/`` followed by their absolute path, and are remapped there when loaded
    (:meth:`remap`)."""
    digest: str = ""
    """SHA-256 over the paths and contents: the cache key of the loaded scene on workers."""

    @classmethod
    def read(
        cls,
        scene_path: str | os.PathLike,
        defaults: Mapping[str, Any] | Sequence[Mapping[str, Any]] = (),
        extra_files: Iterable[str | os.PathLike] = (),
    ) -> "SceneBundle":
        """Reads ``scene_path`` and every file it references (for each mapping of ``defaults``, which
        may change file names through ``$name``), plus ``extra_files``."""
        scene_path = Path(scene_path)
        if not scene_path.is_file():
            raise FileNotFoundError(f"{scene_path}: no such scene file")
        sets = [defaults] if isinstance(defaults, Mapping) else list(defaults) or [{}]
        seen: set[Path] = set()
        folders: set[Path] = set()
        absolute: set[Path] = set()
        for d in sets:
            _referenced_files(scene_path, _defines(d), seen, folders, absolute)
        seen.update(Path(p).resolve() for p in extra_files)
        scene = scene_path.resolve()

        def named_absolutely(p: Path) -> bool:
            return p != scene and any(p == a or a in p.parents for a in absolute)

        relative = [p for p in seen if not named_absolutely(p)]
        rel_folders = [f for f in folders if not named_absolutely(f)]
        root = Path(os.path.commonpath([str(p.parent) for p in relative] + [str(f) for f in rel_folders]))

        def key(p: Path) -> str:
            # Named by an absolute path: kept under __abs__/, remapped on the workers.
            return "__abs__/" + p.as_posix().lstrip("/") if named_absolutely(p) else p.relative_to(root).as_posix()

        files = {}
        h = hashlib.sha256()
        for p in sorted(seen):
            rel = key(p)
            files[rel] = p.read_bytes()
            h.update(rel.encode() + b"\0" + hashlib.sha256(files[rel]).digest())
        # <path> folders must exist on the workers even if no bundled file lies in them: an entry
        # ending in "/" stands for a folder.
        for f in sorted(folders):
            rel = key(f).rstrip("/") + "/"
            if rel != "./" and rel not in files:
                files[rel] = b""
                h.update(rel.encode() + b"\0")
        return cls(scene=scene.relative_to(root).as_posix(), files=files, digest=h.hexdigest())

    @property
    def nbytes(self) -> int:
        """Total size of the files."""
        return sum(len(b) for b in self.files.values())

    def remap(self, directory: str | os.PathLike) -> list[tuple[str, str]]:
        """The loader's ``remap`` for the bundle materialised under ``directory``: absolute names
        are read from ``directory/__abs__``."""
        if any(k.startswith("__abs__/") for k in self.files):
            return [("/", str(Path(directory) / "__abs__"))]
        return []

    def materialise(self, directory: str | os.PathLike) -> Path:
        """Writes the files under ``directory`` and returns the scene file's path there."""
        directory = Path(directory)
        for rel, data in self.files.items():
            target = directory / rel
            if rel.endswith("/"):
                target.mkdir(parents=True, exist_ok=True)
                continue
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        return directory / self.scene


# Per process (driver or Ray worker): materialised bundles and loaded scenes, most recent last.
_DIRS: "OrderedDict[str, tempfile.TemporaryDirectory]" = OrderedDict()
_SCENES: "OrderedDict[tuple, Any]" = OrderedDict()
_CACHE_SIZE = 4


def _scene_from_bundle(bundle: SceneBundle, defines: Mapping[str, str]):
    key = (bundle.digest, tuple(sorted(defines.items())))
    if key in _SCENES:
        _SCENES.move_to_end(key)
        return _SCENES[key]
    if bundle.digest not in _DIRS:
        tmp = tempfile.TemporaryDirectory(prefix="snell-scene-")
        bundle.materialise(tmp.name)
        _DIRS[bundle.digest] = tmp
        while len(_DIRS) > _CACHE_SIZE:
            _DIRS.popitem(last=False)[1].cleanup()
    _DIRS.move_to_end(bundle.digest)
    path = Path(_DIRS[bundle.digest].name) / bundle.scene
    remap = bundle.remap(_DIRS[bundle.digest].name)
    scene, _warnings = _native.load_scene_file(str(path), dict(defines), remap)
    _SCENES[key] = scene
    while len(_SCENES) > _CACHE_SIZE:
        _SCENES.popitem(last=False)
    return scene


def _render_piece(bundle, defines, job, before_task):
    """The body of one Ray task: load (cached per worker) and render one crop × sample range."""
    if before_task is not None:
        before_task(job["index"])
    scene = _scene_from_bundle(bundle, defines)
    return _native.render_partial(
        scene,
        spp=job["spp"],
        seed=job["seed"],
        integrator=job["integrator"],
        max_depth=job["max_depth"],
        threads=job["threads"],
        crop=job["crop"],
        samples=job["samples"],
    )


# --------------------------------------------------------------------------------------------------
# Ray.

_REMOTE = None


def _ray():
    try:
        import ray
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("snell.distributed needs Ray: pip install 'snell[distributed]'") from e
    return ray


def _remote():
    global _REMOTE
    if _REMOTE is None:
        _REMOTE = _ray().remote(_render_piece)
    return _REMOTE


def _check_reachable(address: str, timeout: float) -> None:
    """Fails fast (``ray.init`` retries for minutes) when ``host:port`` or ``ray://host:port`` does not
    accept a TCP connection."""
    target = address[len("ray://"):] if address.startswith("ray://") else address
    host, sep, port = target.rpartition(":")
    if not sep or not port.isdigit():
        return  # "auto", "local" or a form Ray interprets itself
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout).close()
    except OSError as e:
        raise ClusterUnavailable(
            f"cannot reach the Ray cluster at {address!r}: {e}. Is `ray start --head` running there, "
            "and is the port open? See docs/distributed.md"
        ) from e


def _connect(address: str | None, ray_init: Mapping[str, Any] | None, timeout: float = 10.0) -> None:
    ray = _ray()
    if ray.is_initialized():
        return
    if address is not None:
        _check_reachable(address, timeout)
    kwargs = {"log_to_driver": False}
    kwargs.update(ray_init or {})
    try:
        ray.init(address=address, **kwargs)
    except Exception as e:
        where = "a local Ray instance" if address is None else f"the Ray cluster at {address!r}"
        raise ClusterUnavailable(
            f"cannot reach {where}: {type(e).__name__}: {e}. Start a cluster with `ray start --head` "
            "(and `ray start --address=HEAD:6379` on the other machines), then pass address='auto' "
            "or the head's address; see docs/distributed.md"
        ) from e


def split_frame(width: int, height: int, spp: int, tiles=(4, 4), sample_batches: int = 4):
    """The pieces of a frame: a list of ``(crop, samples)``, ``crop`` a half-open ``(x0, y0, x1, y1)``
    from a ``tiles = (columns, rows)`` grid and ``samples`` a half-open ``(start, stop)`` from
    ``sample_batches`` near-equal ranges of ``0..spp`` (each count clamped to what fits)."""

    def split(n: int, k: int):
        k = max(1, min(int(k), n))
        return [(n * i // k, n * (i + 1) // k) for i in range(k)]

    cols, rows = tiles
    return [
        ((x0, y0, x1, y1), s)
        for (y0, y1) in split(height, rows)
        for (x0, x1) in split(width, cols)
        for s in split(spp, sample_batches)
    ]


def _progress_printer(enabled):
    if callable(enabled):
        return enabled
    if not enabled:
        return lambda done, total: None
    tty = sys.stderr.isatty()
    state = {"last": -1}

    def report(done: int, total: int) -> None:
        if tty:
            end = "\n" if done == total else ""
            print(f"\rsnell.distributed: {done}/{total} tasks done", end=end, file=sys.stderr, flush=True)
        else:
            tenth = done * 10 // total
            if tenth != state["last"]:
                state["last"] = tenth
                print(f"snell.distributed: {done}/{total} tasks done", file=sys.stderr, flush=True)

    return report


def _run_frames(
    bundle: SceneBundle,
    frames: Sequence[Mapping[str, str]],
    spp: int | None,
    seed: int,
    integrator: str | None,
    max_depth: int | None,
    tiles,
    sample_batches: int,
    address: str | None,
    progress,
    max_retries: int,
    cpus_per_task: float,
    threads_per_task: int | None,
    ray_init: Mapping[str, Any] | None,
    before_task: Callable[[int], None] | None,
    checkpoint_dir: str | os.PathLike | None = None,
) -> list[bytes]:
    """Renders each frame (a mapping of defines) of the bundle's scene; returns the merged films.
    With ``checkpoint_dir``, finished pieces are kept there and not rendered again."""
    ray = _ray()
    # Load every frame's scene on the driver from the bundle, as workers will: this validates the scene
    # and that the bundle holds every file before any task is sent, and gives resolution and spp.
    jobs, owners = [], []
    for f, defines in enumerate(frames):
        scene = _scene_from_bundle(bundle, defines)
        frame_spp = scene.spp if spp is None else int(spp)
        for crop, samples in split_frame(scene.width, scene.height, frame_spp, tiles, sample_batches):
            jobs.append(
                dict(index=len(jobs), spp=frame_spp, seed=int(seed), integrator=integrator,
                     max_depth=max_depth, threads=threads_per_task, crop=crop, samples=samples)
            )
            owners.append(f)
    results: list[bytes | None] = [None] * len(jobs)
    store = None
    if checkpoint_dir is not None:
        store = _CheckpointDir(Path(checkpoint_dir), bundle, frames, jobs)
        for index, film in store.finished().items():
            results[index] = film
    todo = [j for j in jobs if results[j["index"]] is None]
    report = _progress_printer(progress)
    done = len(jobs) - len(todo)
    report(done, len(jobs))
    if todo:
        _connect(address, ray_init)
        bundle_ref = ray.put(bundle)
    remote = _remote().options(num_cpus=cpus_per_task, max_retries=max_retries, retry_exceptions=False)
    pending = {
        remote.remote(bundle_ref, dict(frames[owners[j["index"]]]), j, before_task): j["index"]
        for j in todo
    }
    try:
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                index = pending.pop(ref)
                results[index] = ray.get(ref)
                if store is not None:
                    store.save(index, results[index])
                done += 1
            report(done, len(jobs))
    except BaseException:
        for ref in pending:
            ray.cancel(ref, force=True)
        raise
    merged = []
    for f in range(len(frames)):
        parts = [r for r, o in zip(results, owners) if o == f]
        merged.append(_native.merge_partials(parts))
    return merged


_CHECKPOINT_FORMAT = "snell-distributed-checkpoint 1"


class _CheckpointDir:
    """A folder of finished pieces: ``manifest.json`` (what render they belong to: the format,
    snell's version, the bundle's digest, every frame's definitions and every piece's job) and one
    ``piece-NNNNNN.film`` per finished piece (the partial film's bytes), each written atomically
    (temporary file, fsync, rename), so a driver killed at any moment leaves only whole pieces."""

    def __init__(self, folder: Path, bundle: SceneBundle, frames, jobs) -> None:
        self.folder = folder
        manifest = {
            "format": _CHECKPOINT_FORMAT,
            "version": _native.__version__,
            "bundle": bundle.digest,
            "frames": [dict(sorted(f.items())) for f in frames],
            "jobs": [{k: (list(v) if isinstance(v, tuple) else v) for k, v in j.items()} for j in jobs],
        }
        folder.mkdir(parents=True, exist_ok=True)
        path = folder / "manifest.json"
        if path.exists():
            try:
                old = json.loads(path.read_text())
            except (OSError, ValueError) as e:
                raise ValueError(f"checkpoint_dir {folder}: unreadable manifest.json ({e})") from e
            if old != manifest:
                what = next(
                    (k for k in ("format", "version", "bundle", "frames", "jobs") if old.get(k) != manifest[k]),
                    "contents",
                )
                names = {"bundle": "scene files", "jobs": "split, spp, seed or integrator"}
                raise ValueError(
                    f"checkpoint_dir {folder} holds pieces of another render (its {names.get(what, what)} "
                    "differ from this one's); use another folder, or delete it to start again"
                )
        else:
            self._write(path, json.dumps(manifest).encode())

    def finished(self) -> dict[int, bytes]:
        out = {}
        for p in self.folder.glob("piece-*.film"):
            try:
                out[int(p.stem.split("-")[1])] = p.read_bytes()
            except (ValueError, OSError):
                continue
        return out

    def save(self, index: int, film: bytes) -> None:
        self._write(self.folder / f"piece-{index:06}.film", film)

    @staticmethod
    def _write(path: Path, data: bytes) -> None:
        tmp = path.with_name(path.name + ".tmp")
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)


def render(
    scene_path: str | os.PathLike | SceneBundle,
    spp: int | None = None,
    seed: int = 0,
    address: str | None = None,
    tiles: tuple[int, int] = (4, 4),
    sample_batches: int = 4,
    *,
    integrator: str | None = None,
    max_depth: int | None = None,
    defaults: Mapping[str, Any] | None = None,
    progress: bool | Callable[[int, int], None] = True,
    max_retries: int = 3,
    cpus_per_task: float = 1,
    threads_per_task: int | None = 1,
    ray_init: Mapping[str, Any] | None = None,
    partial: bool = False,
    checkpoint_dir: str | os.PathLike | None = None,
    _before_task: Callable[[int], None] | None = None,
):
    """Renders one frame across a Ray cluster; returns float32 (height, width, 3), the same bits as
    :func:`snell.render` of the same scene, ``spp`` (default: the scene's) and ``seed``.

    ``scene_path``: a scene file (read with its assets into a :class:`SceneBundle`), or a bundle.
    ``tiles = (columns, rows)`` × ``sample_batches`` pieces, one Ray task each, ``cpus_per_task`` CPUs
    and ``threads_per_task`` render threads (None: all cores of the worker's machine). ``defaults``:
    the scene's ``-D`` parameters. ``progress``: print ``done/total`` to stderr as tasks finish (or a
    callable ``progress(done, total)``). Tasks lost to a dead worker or node are retried up to
    ``max_retries`` times; the image is still identical. ``ray_init``: extra ``ray.init`` arguments when
    this call connects. ``partial=True`` returns the merged partial film as bytes instead.
    ``checkpoint_dir``: a folder where each finished piece is kept (with a manifest of the render);
    a driver restarted with the same folder and arguments renders only the missing pieces, and the
    image is still identical (another render's folder is refused).
    Raises :class:`ClusterUnavailable` when the cluster cannot be reached.
    """
    d = _defines(defaults or {})
    bundle = scene_path if isinstance(scene_path, SceneBundle) else SceneBundle.read(scene_path, d)
    (film,) = _run_frames(
        bundle, [d], spp, seed, integrator, max_depth, tiles, sample_batches, address, progress,
        max_retries, cpus_per_task, threads_per_task, ray_init, _before_task, checkpoint_dir,
    )
    return film if partial else _native.partial_to_array(film)


def render_frames(
    scene_path: str | os.PathLike | SceneBundle,
    frames: Sequence[Mapping[str, Any]],
    spp: int | None = None,
    seed: int = 0,
    address: str | None = None,
    tiles: tuple[int, int] = (2, 2),
    sample_batches: int = 1,
    *,
    output: str | None = None,
    exposure: float = 0.0,
    integrator: str | None = None,
    max_depth: int | None = None,
    defaults: Mapping[str, Any] | None = None,
    progress: bool | Callable[[int, int], None] = True,
    max_retries: int = 3,
    cpus_per_task: float = 1,
    threads_per_task: int | None = 1,
    ray_init: Mapping[str, Any] | None = None,
    checkpoint_dir: str | os.PathLike | None = None,
    _before_task: Callable[[int], None] | None = None,
):
    """Renders the frames of an animation across a Ray cluster, all frames' tasks in flight at once.

    ``frames``: one mapping of ``-D``-style scene parameters per frame (``[{"angle": 0}, {"angle": 5}]``),
    applied over ``defaults``. Returns the images (float32 (height, width, 3)) in frame order, or with
    ``output`` (a pattern such as ``"frame_{:04}.exr"``, formatted with the frame number) writes them
    (``.exr``: a mergeable partial film with R, G, B; ``.png``: 8-bit sRGB) and returns the paths.
    Each frame is bit-identical to :func:`snell.render` of that frame. Other arguments (``checkpoint_dir``
    among them) as :func:`render`.
    """
    base = _defines(defaults or {})
    per_frame = [{**base, **_defines(f)} for f in frames]
    if not per_frame:
        return []
    bundle = (
        scene_path if isinstance(scene_path, SceneBundle) else SceneBundle.read(scene_path, per_frame)
    )
    films = _run_frames(
        bundle, per_frame, spp, seed, integrator, max_depth, tiles, sample_batches, address, progress,
        max_retries, cpus_per_task, threads_per_task, ray_init, _before_task, checkpoint_dir,
    )
    if output is None:
        return [_native.partial_to_array(f) for f in films]
    paths = []
    for number, film in enumerate(films):
        path = Path(output.format(number))
        path.parent.mkdir(parents=True, exist_ok=True)
        _native.write_partial(str(path), film, exposure)
        paths.append(path)
    return paths
