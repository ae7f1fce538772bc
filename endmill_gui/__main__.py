"""``python -m endmill_gui``: open the designer's window."""

import sys

from endmill_gui.gui.app import main

sys.exit(main())
