"""`rdsl live FILE`: a local 3D page (viser) that runs the program on every save, plays its
trace, lets the user jog the arms and copy poses, plus a small HTTP API for editors
(docs/live.md).

Modules by concern: `literals` (poses as program text), `playback` (a trace's joints and
objects at a time), `jogging` (the jogged robot: FK, IK, limits), `snapshot` (check and run
the file), `watch` (the save poller), `http_api` (the API server), `page` (the viser scene
and panel), `command` (the command's start-up and main loop).
"""
