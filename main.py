"""Launch EndMill Studio: ``python main.py [--preset NAME] [DESIGN.endmill.json]``."""

import sys

from endmill_gui.gui.app import main

if __name__ == "__main__":
    sys.exit(main())
