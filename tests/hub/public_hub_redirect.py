"""Send huggingface_hub's requests for the public hub host to the local fake hub.

`ModelCard.validate()` posts to the fixed address https://huggingface.co/api/validate-yaml
whatever HF_ENDPOINT says, so a policy push would reach the internet (or fail offline) without
this. It is installed as huggingface_hub's HTTP client factory, in tests only.
"""

from __future__ import annotations

import httpx
from huggingface_hub import set_client_factory
from huggingface_hub.utils._http import default_client_factory, hf_request_event_hook

PUBLIC_HUB_HOSTS = frozenset({"huggingface.co", "hub-ci.huggingface.co"})


class PublicHubRedirect(httpx.BaseTransport):
    """Rewrites requests for a public hub host to `endpoint`; passes every other request through."""

    def __init__(self, endpoint: str):
        self._target = httpx.URL(endpoint)
        self._inner = httpx.HTTPTransport()

    def handle_request(self, request: httpx.Request) -> httpx.Response:
        if request.url.host in PUBLIC_HUB_HOSTS:
            request.url = request.url.copy_with(
                scheme=self._target.scheme, host=self._target.host, port=self._target.port
            )
            request.headers["Host"] = f"{self._target.host}:{self._target.port}"
        return self._inner.handle_request(request)

    def close(self) -> None:
        self._inner.close()


def install(endpoint: str) -> None:
    """Make every huggingface_hub request for the public hub go to `endpoint` instead."""

    def redirecting_client() -> httpx.Client:
        # Same settings as huggingface_hub's default client, plus the redirecting transport.
        return httpx.Client(
            transport=PublicHubRedirect(endpoint),
            event_hooks={"request": [hf_request_event_hook]},
            follow_redirects=True,
            timeout=None,
        )

    set_client_factory(redirecting_client)


def uninstall() -> None:
    set_client_factory(default_client_factory)
