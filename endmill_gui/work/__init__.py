"""The work the window hands to its worker processes, and those processes: never Qt or PyVista.

`process` runs the worker processes (their warm-up, stop tokens, results through shared
memory, exit with the application); `tunings` holds the scheduler's tunings and their switches;
`frame_parts` computes the pieces of one frame (body, edges, sections, inertia); `studies` the
versus-a-field studies; `sweeps` the designs a study sweeps. An import-linter contract keeps
this package free of Qt and PyVista, so a worker starts without them.
"""
