"""PyVista layer: meshes from the model's arrays, the shared scene, exports, screenshots.

Never imports Qt (an import-linter contract keeps it so). Importing the package imports
nothing else: a worker process loads `arrays` (pure numpy) without PyVista.
"""
