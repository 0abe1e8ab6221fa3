"""Loaded at start-up by test subprocesses (the hub tests put this folder on PYTHONPATH).

It redirects the public hub address to the fake hub named by FAKE_HUB_PUBLIC_REDIRECT, so that
`lerobot-train --policy.push_to_hub=true` run as a real CLI never reaches the internet.
"""

import os
import sys
from pathlib import Path

if os.environ.get("FAKE_HUB_PUBLIC_REDIRECT"):
    sys.path.append(str(Path(__file__).resolve().parents[1]))
    import public_hub_redirect

    public_hub_redirect.install(os.environ["FAKE_HUB_PUBLIC_REDIRECT"])
