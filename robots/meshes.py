"""Mesh files of a URDF: where `<mesh filename="...">` points, found next to the URDF.

URDFs written for ROS name meshes by `package://PKG/path` URIs, which ROS resolves through
its package index; rdsl has none, so it looks next to the URDF, as a package is laid out on
disk: `path` is taken inside the nearest of the URDF's folder and its ancestors that is
called PKG, holds a folder PKG, or has a `package.xml` whose `<name>` is PKG, and where the
file exists (example-robot-data's PR2: `package://example-robot-data/robots/
pr2_description/meshes/...` from `.../example-robot-data/robots/pr2_description/urdf/`).
`file:///abs/path` is that path; any other name is relative to the URDF's folder.

The PyBullet back end loads a copy of the URDF with every mesh name replaced by the file
found here, and refuses a URDF whose meshes are not all found, naming the first one's line
(PyBullet itself only says "Cannot load URDF file"); the other back ends need no meshes.
"""

from __future__ import annotations

import re
from pathlib import Path
from urllib.parse import unquote, urlparse
from xml.sax.saxutils import quoteattr, unescape

import attrs

from rdsl.robots.xmltree import XmlElement, parse_xml_file

_PACKAGE_NAME = re.compile(r"<name>\s*([^<\s]+)\s*</name>")


@attrs.frozen
class MeshReference:
    """One `<mesh filename>` of a URDF: the name as written, where, and the file found."""

    uri: str
    line: int
    col: int
    path: Path | None

    @property
    def found(self) -> bool:
        return self.path is not None


def resolve_mesh(uri: str, urdf_dir: Path) -> Path | None:
    """The existing file that a mesh name in a URDF in `urdf_dir` means, or None."""
    if uri.startswith("package://"):
        package, _, rest = uri[len("package://"):].partition("/")
        for folder in (urdf_dir, *urdf_dir.parents):
            for root in _package_roots(folder, package):
                candidate = root / unquote(rest)
                if candidate.is_file():
                    return candidate.resolve()
        return None
    if uri.startswith("file://"):
        candidate = Path(unquote(urlparse(uri).path))
    else:
        candidate = Path(uri) if Path(uri).is_absolute() else urdf_dir / uri
    return candidate.resolve() if candidate.is_file() else None


def _package_roots(folder: Path, package: str) -> list[Path]:
    """The folders that `package://package/` could mean, seen from `folder`."""
    roots = []
    if folder.name == package:
        roots.append(folder)
    if (folder / package).is_dir():
        roots.append(folder / package)
    manifest = folder / "package.xml"
    if folder not in roots and manifest.is_file():
        try:
            found = _PACKAGE_NAME.search(manifest.read_text(errors="replace"))
        except OSError:
            found = None
        if found is not None and found.group(1) == package:
            roots.append(folder)
    return roots


def mesh_references(urdf: Path) -> list[MeshReference]:
    """Every mesh a URDF names (visual and collision), in document order, resolved.

    Raises `RobotLoadError` if the file cannot be read or parsed (the loader's diagnostics).
    """
    _, root = parse_xml_file(urdf)
    folder = urdf.resolve().parent
    found: list[MeshReference] = []
    for mesh in _meshes(root):
        uri = mesh.attrib.get("filename", "").strip()
        if uri:
            found.append(MeshReference(uri, mesh.line, mesh.col, resolve_mesh(uri, folder)))
    return found


def _meshes(root: XmlElement) -> list[XmlElement]:
    found: list[XmlElement] = []
    for link in root.iter("link"):
        for part in (*link.iter("visual"), *link.iter("collision")):
            for geometry in part.iter("geometry"):
                found.extend(geometry.iter("mesh"))
    return found


_FILENAME = re.compile(r"""(\bfilename\s*=\s*)("[^"]*"|'[^']*')""")


@attrs.frozen
class ResolvedUrdf:
    """A URDF's text with the mesh names found replaced by absolute paths, and its meshes."""

    text: str
    references: tuple[MeshReference, ...]

    @property
    def missing(self) -> tuple[MeshReference, ...]:
        """The meshes that were not found."""
        return tuple(r for r in self.references if r.path is None)

    @property
    def needs_copy(self) -> bool:
        """Whether a reader that resolves only names relative to the file (PyBullet) needs
        this text rather than the file: some mesh is named by a `package://` or `file://`
        URI."""
        return any(r.uri.startswith(("package://", "file://")) for r in self.references)


def urdf_with_resolved_meshes(urdf: Path) -> ResolvedUrdf:
    """The URDF's text with every mesh name that was found replaced by its absolute path."""
    references = mesh_references(urdf)
    resolved = {r.uri: r.path for r in references if r.path is not None}
    text = urdf.read_bytes().decode("utf-8", errors="replace")

    def replace(match: re.Match[str]) -> str:
        name = unescape(match.group(2)[1:-1], {"&quot;": '"', "&apos;": "'"}).strip()
        path = resolved.get(name)
        return match.group(0) if path is None else match.group(1) + quoteattr(str(path))

    return ResolvedUrdf(_FILENAME.sub(replace, text), tuple(references))
