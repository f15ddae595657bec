"""Safe XML reading with source positions, shared by the URDF and SRDF readers.

Every robot description file is parsed here first, with defusedxml: a DTD, an entity
declaration or an external reference is rejected before anything is expanded or fetched
(code `robot-xml-forbidden`), so later readers (yourdfpy, pinocchio, PyBullet) only ever see
plain, checked XML. The result is a small immutable tree whose elements keep the line and
column of their start tag, so that every later diagnostic can point into the file.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import attrs
import defusedxml.ElementTree as DET
from defusedxml.common import DefusedXmlException, DTDForbidden, EntitiesForbidden

from rdsl.ast_spec.source import Diagnostic
from rdsl.robots.errors import RobotLoadError, robot_error


@attrs.frozen
class XmlElement:
    """One element: tag, attributes, child elements, and where its start tag is (1-based)."""

    tag: str
    attrib: dict[str, str]
    children: tuple[XmlElement, ...]
    line: int
    col: int

    def iter(self, tag: str) -> Iterator[XmlElement]:
        """The direct children with this tag, in document order."""
        return (c for c in self.children if c.tag == tag)

    def first(self, tag: str) -> XmlElement | None:
        return next(self.iter(tag), None)


@attrs.define
class _Open:
    tag: str
    attrib: dict[str, str]
    line: int
    col: int
    children: list[XmlElement] = attrs.field(factory=list)


class _PositionBuilder:
    """A parser target that builds `XmlElement`s, reading positions from the expat parser."""

    def __init__(self) -> None:
        self.parser: DET.DefusedXMLParser | None = None
        self._stack: list[_Open] = []
        self.root: XmlElement | None = None

    def _position(self) -> tuple[int, int]:
        expat = getattr(self.parser, "parser", None)
        if expat is None:
            return (1, 1)
        return (int(expat.CurrentLineNumber), int(expat.CurrentColumnNumber) + 1)

    def start(self, tag: str, attrib: dict[str, str]) -> None:
        line, col = self._position()
        self._stack.append(_Open(tag, dict(attrib), line, col))

    def end(self, tag: str) -> None:
        done = self._stack.pop()
        element = XmlElement(done.tag, done.attrib, tuple(done.children), done.line, done.col)
        if self._stack:
            self._stack[-1].children.append(element)
        else:
            self.root = element

    def data(self, data: str) -> None:
        """Text content is not used by URDF or SRDF."""

    def close(self) -> XmlElement | None:
        return self.root


def read_bytes(path: Path) -> bytes:
    """The file's content, or `RobotLoadError` (`robot-file`) if it cannot be read."""
    try:
        return path.read_bytes()
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise RobotLoadError(
            [robot_error(str(path), 1, 1, "robot-file", f"cannot read {path}: {reason}")]
        ) from None


def parse_xml(data: bytes, file: str) -> XmlElement:
    """Parse `data` safely; malformed or hostile XML raises `RobotLoadError`."""
    builder = _PositionBuilder()
    parser = DET.DefusedXMLParser(
        target=builder, forbid_dtd=True, forbid_entities=True, forbid_external=True
    )
    builder.parser = parser
    problem: Diagnostic | None = None
    try:
        parser.feed(data)
        parser.close()
    except DefusedXmlException as exc:
        line, col = builder._position()
        if isinstance(exc, DTDForbidden):
            what = "a document type declaration (DTD)"
        elif isinstance(exc, EntitiesForbidden):
            what = f"an entity declaration ({getattr(exc, 'name', '?')})"
        else:
            what = "an external entity reference"
        message = f"the XML contains {what}; robot descriptions may not use DTDs or entities"
        problem = robot_error(file, line, col, "robot-xml-forbidden", message)
    except DET.ParseError as exc:
        line, col = getattr(exc, "position", (1, 0))
        message = f"malformed XML: {exc}"
        problem = robot_error(file, line, col + 1, "robot-xml", message)
    except (ValueError, UnicodeError) as exc:
        line, col = builder._position()
        problem = robot_error(file, line, col, "robot-xml", f"malformed XML: {exc}")
    if problem is not None:
        raise RobotLoadError([problem])
    if builder.root is None:
        raise RobotLoadError([robot_error(file, 1, 1, "robot-xml", "the file has no XML root")])
    return builder.root


def parse_xml_file(path: Path) -> tuple[bytes, XmlElement]:
    """Read and safely parse a file; returns the checked bytes and the positioned tree."""
    data = read_bytes(path)
    return data, parse_xml(data, str(path))
