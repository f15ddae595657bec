"""Files the back ends and the command line write for the user: always atomically, and in a
build directory only the files rdsl generated.

Every output file is written to a temporary file beside it and renamed into place, so a
failed or interrupted run never leaves a half-written file behind.

`rdsl build -o DIR` (every back end) writes into an `OutputDirectory`. Its marker file
`MARKER` lists every file the build generated with the SHA-256 of its bytes, so that the next
build into DIR knows which files are rdsl's and whether the user has edited them since:

- it rewrites the files it generates, and refuses (`OutputConflict`, naming each file) to
  overwrite one that is not rdsl's unmodified output: a generated file the user edited, or a
  file of the user's that has the name of a file the build now generates. `force=True`
  overwrites those (and only those);
- it removes a file an earlier build generated and this one does not, if it is unmodified;
  an edited one is kept and is from then on the user's;
- it never touches any other file or folder (a `NOTES.md`, `src/extra.cpp`, `build/`).

A directory that holds user files and no marker is refused unless `force=True`; forced, the
build writes its files beside the user's and deletes nothing. A marker without a file list (the
one-line text rdsl wrote before the list existed, or a marker that cannot be read) is
"legacy": rdsl cannot tell which files it wrote, so it deletes nothing and overwrites a
file only if its content is what the build writes anyway; any other existing file of the new
build's is a conflict. The reasons are in docs/decisions.md ("Command line").

While a build writes, the marker also lists the files it is rewriting as `pending`: if the
process dies half-way, the next build knows those files are rdsl's whatever they hold.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path, PurePosixPath
from types import TracebackType

import attrs

MARKER = ".rdsl-package"
"""The marker file of a directory that `rdsl build` wrote (any back end): its file list."""

MARKER_FORMAT = 2
"""The marker's format: 2 lists the files and their hashes (1, a line of text, did not)."""


def write_atomically(path: Path, write: Callable[[Path], None]) -> None:
    """Call `write(tmp)` for a temporary file beside `path`, then rename it to `path`."""
    path = Path(path)
    tmp = _temporary_beside(path)
    try:
        write(tmp)
        os.chmod(tmp, 0o644)  # mkstemp makes the file private; outputs are ordinary files
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text_atomically(path: Path, text: str) -> None:
    """A UTF-8 text file, written through a temporary file and renamed."""
    def write(tmp: Path) -> None:
        tmp.write_text(text, encoding="utf-8")

    write_atomically(path, write)


def _temporary_beside(path: Path) -> Path:
    directory = path.parent if str(path.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=directory)
    os.close(fd)
    return Path(tmp)


def digest(data: bytes) -> str:
    """The hash the marker records: SHA-256 of the bytes, as hex."""
    return hashlib.sha256(data).hexdigest()


def file_digest(path: Path) -> str | None:
    """`digest` of a regular file's bytes; None for anything else (missing, folder, link)."""
    if path.is_symlink() or not path.is_file():
        return None
    return digest(path.read_bytes())


class OutputConflict(FileExistsError):
    """A build would overwrite or cannot write files that are not rdsl's unmodified output.

    `paths` are the files (as the user names them: DIR/relative); the message says why each
    one is refused and what to do.
    """

    def __init__(self, message: str, paths: tuple[Path, ...] = ()) -> None:
        super().__init__(message)
        self.paths = paths

    def __str__(self) -> str:
        return str(self.args[0])


@attrs.frozen
class Marker:
    """What a directory's marker says: the files rdsl generated there (relative POSIX path
    -> SHA-256), the files it was rewriting when it stopped, and whether it is legacy (no
    file list: written by an older rdsl, or unreadable)."""

    backend: str | None
    files: Mapping[str, str]
    pending: frozenset[str] = frozenset()
    legacy: bool = False


def _safe_relative(name: object) -> str | None:
    """`name` if it is a relative path inside the directory (no `..`, not the marker)."""
    if not isinstance(name, str) or not name or "\\" in name:
        return None
    pure = PurePosixPath(name)
    if pure.is_absolute() or ".." in pure.parts or pure.parts == (MARKER,) \
            or str(pure) != name:
        return None
    return name


def read_marker(root: Path) -> Marker | None:
    """The marker of `root`, or None if it has none. A marker that is not a format-2 file
    list is legacy; entries that would name a path outside `root` are dropped."""
    path = Path(root) / MARKER
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError):
        return Marker(None, {}, legacy=True)
    if not isinstance(data, dict) or data.get("format") != MARKER_FORMAT \
            or not isinstance(data.get("files"), dict):
        return Marker(None, {}, legacy=True)
    files = {name: value for name, value in data["files"].items()
             if _safe_relative(name) is not None and isinstance(value, str)}
    pending = data.get("pending", [])
    pending_names = frozenset(name for name in pending if _safe_relative(name) is not None) \
        if isinstance(pending, list) else frozenset()
    backend = data.get("backend")
    return Marker(backend if isinstance(backend, str) else None, files, pending_names)


def marker_text(backend: str, files: Mapping[str, str], pending: Iterable[str] = ()) -> str:
    """The marker file's JSON: the note for a reader, the back end and the file list."""
    data: dict[str, object] = {
        "note": "rdsl build wrote the files listed here (SHA-256 of each). A later build "
                "rewrites only these, refuses to overwrite one you edited unless --force, "
                "and never touches any other file in this directory.",
        "format": MARKER_FORMAT,
        "backend": backend,
        "files": dict(sorted(files.items())),
    }
    names = sorted(set(pending))
    if names:
        data["pending"] = names
    return json.dumps(data, indent=2) + "\n"


def _not_a_folder(root: Path, relative: str) -> Path | None:
    """The first parent of `root/relative` below `root` that exists and is not a folder."""
    current = root
    for part in PurePosixPath(relative).parts[:-1]:
        current = current / part
        if current.is_symlink() or (current.exists() and not current.is_dir()):
            return current
    return None


class OutputDirectory:
    """A build directory being written: `prepare` checks it, `write` writes generated files,
    and leaving the `with` block records them in the marker (module doc).

    On a normal exit the files the build no longer generates are removed if unmodified; if
    the block raises, nothing is removed and the marker records what was written.
    """

    def __init__(self, root: Path, backend: str, outputs: frozenset[str],
                 previous: Marker | None, stale: tuple[str, ...]) -> None:
        self.root = root
        self.backend = backend
        self.outputs = outputs
        self.previous = previous
        self.stale = stale
        self.written: dict[str, str] = {}

    @classmethod
    def prepare(cls, root: Path, backend: str, outputs: Mapping[str, bytes | None],
                force: bool = False) -> OutputDirectory:
        """Check that a build may write `outputs` (relative path -> bytes, or None if not
        known before the build runs) into `root`, create `root` and mark the outputs pending.

        Raises NotADirectoryError if `root` is a file, OutputConflict (a FileExistsError)
        naming the files it refuses (module doc); `force` lifts the refusals that only
        protect a user's content, not those that would need a folder to be deleted.
        """
        root = Path(root)
        for name in outputs:
            if _safe_relative(name) != name:
                raise ValueError(f"not a relative output path: {name!r}")
        if root.exists() and not root.is_dir():
            raise NotADirectoryError(f"{root} exists and is not a directory")
        marker_path = root / MARKER
        if marker_path.is_symlink() or (marker_path.exists() and not marker_path.is_file()):
            raise OutputConflict(f"{marker_path} is not rdsl's marker file; move it away",
                                 (marker_path,))
        previous = read_marker(root) if root.is_dir() else None
        if previous is None and not force and root.is_dir() and any(root.iterdir()):
            raise OutputConflict(
                f"{root} is not empty and was not created by rdsl build; choose another "
                "directory or pass --force (which writes rdsl's files beside yours and "
                "deletes nothing)", (root,))
        blocked, refused = cls._conflicts(root, outputs, previous)
        if blocked:
            raise OutputConflict(
                "the build cannot write " + ", ".join(f"{p} ({why})" for p, why in blocked)
                + "; move it away and build again", tuple(p for p, _ in blocked))
        if refused and not force:
            raise OutputConflict(
                "the build would overwrite " + "; ".join(f"{p} ({why})" for p, why in refused)
                + ". Move your changes elsewhere, or pass --force to overwrite "
                + ("it" if len(refused) == 1 else "them")
                + " (no other file is touched)", tuple(p for p, _ in refused))
        stale = tuple(sorted(name for name in (previous.files if previous else {})
                             if name not in outputs and cls._unmodified(root, previous, name)))
        directory = cls(root, backend, frozenset(outputs), previous, stale)
        root.mkdir(parents=True, exist_ok=True)
        directory._write_marker(pending=directory.outputs | (previous.pending if previous
                                                            else frozenset()))
        return directory

    @staticmethod
    def _unmodified(root: Path, marker: Marker | None, name: str) -> bool:
        """Whether `root/name` is still what rdsl wrote there (so it may be replaced)."""
        if marker is None or (name not in marker.files and name not in marker.pending):
            return False
        if _not_a_folder(root, name) is not None:
            return False
        path = root / name
        if not path.resolve().is_relative_to(root.resolve()):
            return False  # a folder on the way is a link out of the directory
        found = file_digest(path)
        return found is not None and (name in marker.pending or found == marker.files[name])

    @classmethod
    def _conflicts(cls, root: Path, outputs: Mapping[str, bytes | None],
                   previous: Marker | None
                   ) -> tuple[list[tuple[Path, str]], list[tuple[Path, str]]]:
        """(files no build can write without deleting something, files --force may
        overwrite), each with the reason."""
        blocked: list[tuple[Path, str]] = []
        refused: list[tuple[Path, str]] = []
        for name, data in sorted(outputs.items()):
            path = root / name
            in_the_way = _not_a_folder(root, name)
            if in_the_way is not None:
                blocked.append((in_the_way, f"not a folder (or a link), and rdsl writes {name} "
                                "inside it"))
                continue
            if not path.exists() and not path.is_symlink():
                continue
            if path.is_dir() and not path.is_symlink():
                blocked.append((path, "a folder where rdsl writes a file"))
                continue
            if previous is None or cls._unmodified(root, previous, name):
                continue  # forced into a foreign directory, or rdsl's unmodified output
            if path.is_symlink():
                refused.append((path, "a link, not a file rdsl wrote"))
            elif name in previous.files:
                refused.append((path, "generated by rdsl and edited since"))
            elif previous.legacy:
                if data is not None and file_digest(path) == digest(data):
                    continue  # already what this build writes
                refused.append((path, "the directory was written by an older rdsl that did "
                                "not record its files, so rdsl cannot tell whether you "
                                "edited it"))
            else:
                refused.append((path, "not generated by rdsl"))
        return blocked, refused

    def write(self, files: Mapping[str, bytes]) -> None:
        """Write generated files: all to temporaries first, then each renamed into place.

        A file that already holds exactly these bytes is left as it is, so its modification
        time stays and a build system in the directory (`DIR/build`) does not redo its work.
        """
        for name in files:
            if name not in self.outputs:
                raise ValueError(f"{name} was not prepared as an output")
        staged: list[tuple[Path, Path, str]] = []
        try:
            for name, data in files.items():
                path = self.root / name
                if file_digest(path) == digest(data):
                    self.written[name] = digest(data)
                    continue
                path.parent.mkdir(parents=True, exist_ok=True)
                tmp = _temporary_beside(path)
                staged.append((tmp, path, name))
                tmp.write_bytes(data)
                os.chmod(tmp, 0o644)
            while staged:
                tmp, path, name = staged[0]
                os.replace(tmp, path)
                staged.pop(0)
                self.written[name] = digest(files[name])
        finally:
            for tmp, _, _ in staged:
                tmp.unlink(missing_ok=True)

    def record(self, name: str) -> None:
        """Record a generated file that another writer put at `root/name` (atomically)."""
        if name not in self.outputs:
            raise ValueError(f"{name} was not prepared as an output")
        found = file_digest(self.root / name)
        if found is not None:
            self.written[name] = found

    def __enter__(self) -> OutputDirectory:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 traceback: TracebackType | None) -> None:
        files = dict(self.written)
        unwritten = self.outputs - files.keys()
        previous = self.previous
        if kind is not None:
            # A failed build removes nothing, and what it may have half done stays rdsl's.
            for name in self.stale:
                found = file_digest(self.root / name)
                if found is not None:
                    files[name] = found
            self._write_marker(files=files, pending=unwritten)
            return
        for name in unwritten:  # prepared but not written: rdsl's only if still unmodified
            if previous is not None and name in previous.files \
                    and file_digest(self.root / name) == previous.files[name]:
                files[name] = previous.files[name]
        for name in self.stale:
            self._remove(name)
        self._write_marker(files=files)

    def _remove(self, name: str) -> None:
        """Delete a stale generated file if it is still unmodified, then the folders that
        this left empty."""
        if not self._unmodified(self.root, self.previous, name):
            return  # edited while the build ran: the user's now
        path = self.root / name
        path.unlink(missing_ok=True)
        parent = path.parent
        while parent != self.root:
            try:
                parent.rmdir()  # only succeeds if empty: nothing of the user's is lost
            except OSError:
                break
            parent = parent.parent

    def _write_marker(self, files: Mapping[str, str] | None = None,
                      pending: Iterable[str] = ()) -> None:
        if files is None:  # while writing: the earlier list, plus what is being rewritten
            files = dict(self.previous.files) if self.previous else {}
        write_text_atomically(self.root / MARKER, marker_text(self.backend, files, pending))
