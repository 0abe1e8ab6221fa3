"""Fixtures that point huggingface_hub and LeRobot at a fake hub on 127.0.0.1, for one test.

`hub` starts nothing per test: one server runs for the session, and each test gets it emptied,
with HF_ENDPOINT, a dummy HF_TOKEN, a fresh HF_HOME / LeRobot cache and the public-address
redirect in place, and all of it undone afterwards. The suite's HF_HUB_OFFLINE=1 is lifted for
the test only: the fake hub is the only thing it can reach.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

HUB_TEST_DIR = Path(__file__).resolve().parent
sys.path.insert(0, str(HUB_TEST_DIR))  # --import-mode=importlib does not add test folders

import public_hub_redirect  # noqa: E402
from fake_hub import FakeHub  # noqa: E402

FAKE_TOKEN = "hf_fakeHubTestToken0123456789"  # dummy; the fake hub accepts only this one


@dataclass
class HubSession:
    server: FakeHub
    env: dict[str, str]  # what a subprocess needs in its environment to use the fake hub

    @property
    def url(self) -> str:
        return self.server.url

    @property
    def token(self) -> str:
        return self.server.token

    def subprocess_env(self) -> dict[str, str]:
        """os.environ plus the fake hub settings and the start-up redirect (sitecustomize)."""
        env = {**os.environ, **self.env}
        site = str(HUB_TEST_DIR / "subprocess_site")
        env["PYTHONPATH"] = os.pathsep.join(p for p in (site, os.environ.get("PYTHONPATH")) if p)
        env["FAKE_HUB_PUBLIC_REDIRECT"] = self.server.url
        return env


@pytest.fixture(scope="session")
def fake_hub_server(tmp_path_factory):
    server = FakeHub(tmp_path_factory.mktemp("fake_hub_storage"), token=FAKE_TOKEN).start()
    yield server
    server.stop()


@pytest.fixture
def hub(fake_hub_server, tmp_path, monkeypatch):
    from huggingface_hub import constants, hf_api

    fake_hub_server.reset()
    url = fake_hub_server.url
    hf_home = tmp_path / "hf_home"
    env = {
        "HF_ENDPOINT": url,
        "HF_TOKEN": FAKE_TOKEN,
        "HF_HUB_OFFLINE": "0",
        "HF_HOME": str(hf_home),
        "HF_HUB_CACHE": str(hf_home / "hub"),
        "HF_LEROBOT_HOME": str(hf_home / "lerobot"),
        "HF_HUB_DISABLE_TELEMETRY": "1",
    }
    for key, value in env.items():
        monkeypatch.setenv(key, value)

    # huggingface_hub read its settings at import time: set the module values too.
    monkeypatch.setattr(constants, "ENDPOINT", url)
    monkeypatch.setattr(constants, "HUGGINGFACE_CO_URL_TEMPLATE", url + "/{repo_id}/resolve/{revision}/{filename}")
    monkeypatch.setattr(constants, "HF_HUB_OFFLINE", False)
    monkeypatch.setattr(constants, "HF_HUB_CACHE", env["HF_HUB_CACHE"])
    monkeypatch.setattr(hf_api.api, "endpoint", url)  # the module-level HfApi behind hf_api.upload_folder & co
    _point_loaded_lerobot_caches_at(Path(env["HF_LEROBOT_HOME"]), monkeypatch)

    public_hub_redirect.install(url)
    yield HubSession(server=fake_hub_server, env=env)
    public_hub_redirect.uninstall()


def _point_loaded_lerobot_caches_at(lerobot_home: Path, monkeypatch) -> None:
    """LeRobot copies its cache paths into modules at import; patch the copies already made."""
    for module_name in ("lerobot.utils.constants", "lerobot.datasets.lerobot_dataset", "lerobot.datasets.dataset_metadata"):
        module = sys.modules.get(module_name)
        if module is None:
            continue  # not imported yet: it will read HF_LEROBOT_HOME from the environment
        if hasattr(module, "HF_LEROBOT_HOME"):
            monkeypatch.setattr(module, "HF_LEROBOT_HOME", lerobot_home)
        if hasattr(module, "HF_LEROBOT_HUB_CACHE"):
            monkeypatch.setattr(module, "HF_LEROBOT_HUB_CACHE", lerobot_home / "hub")
