"""A local stand-in for the Hugging Face Hub's HTTP API, for tests (stdlib server in a thread).

It speaks the part of the API that `huggingface_hub` 1.x and LeRobot 0.6.1 call: repo create /
delete / info, preupload (always answers uploadMode "regular", so file content comes inline in
the commit and no LFS or Xet storage is involved), ndjson commits, tree and commit listings,
refs, tags, branches, HEAD/GET `resolve` with the ETag / X-Repo-Commit headers the download
cache keys on, YAML validation, whoami. Errors carry the `X-Error-Code` header the client turns
into RepositoryNotFoundError / RevisionNotFoundError / EntryNotFoundError.

Writes need `Authorization: Bearer <token>` with the server's token; reads are public. The
request log holds method, path and status only: headers (and so tokens) are never logged.
"""

from __future__ import annotations

import base64
import json
import logging
import re
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from urllib.parse import parse_qs, unquote, urlsplit

import yaml
from fake_hub_store import DEFAULT_BRANCH, HubError, HubStore, Repo

logger = logging.getLogger("fake_hub")

API_REPO_ROUTE = re.compile(r"^/api/(models|datasets|spaces)/([^/]+)/([^/]+)(?:/(.*))?$")
RESOLVE_ROUTE = re.compile(r"^/(?:(datasets|spaces)/)?([^/]+)/([^/]+)/resolve/([^/]+)/(.+)$")
URL_PREFIX = {"model": "", "dataset": "datasets/", "space": "spaces/"}
FAKE_USER = "user"


class FakeHub:
    """The server plus its switches. `start()` binds 127.0.0.1 on a free port."""

    def __init__(self, root: Path, token: str):
        self.store = HubStore(root)
        self.token = token
        self.fail_commits = False  # when True, every commit answers 500 and changes nothing
        self.request_log: list[str] = []
        self._httpd: ThreadingHTTPServer | None = None
        self._thread: threading.Thread | None = None

    @property
    def url(self) -> str:
        host, port = self._httpd.server_address[:2]
        return f"http://{host}:{port}"

    def start(self) -> FakeHub:
        self._httpd = ThreadingHTTPServer(("127.0.0.1", 0), _HubRequestHandler)
        self._httpd.daemon_threads = True
        self._httpd.hub = self
        self._thread = threading.Thread(target=self._httpd.serve_forever, name="fake-hub", daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        self._httpd.shutdown()
        self._httpd.server_close()
        self._thread.join(timeout=5)

    def reset(self) -> None:
        self.store.clear()
        self.fail_commits = False
        self.request_log.clear()

    def repo_url(self, repo: Repo) -> str:
        return f"{self.url}/{URL_PREFIX[repo.repo_type]}{repo.repo_id}"


class _HubRequestHandler(BaseHTTPRequestHandler):
    protocol_version = "HTTP/1.1"  # keep-alive, as httpx expects; every answer sets Content-Length

    @property
    def hub(self) -> FakeHub:
        return self.server.hub

    # Logging: the request line and status only, never headers (they carry the token).
    def log_request(self, code="-", size="-") -> None:
        line = f"{self.command} {urlsplit(self.path).path} -> {code}"
        self.hub.request_log.append(line)
        logger.debug(line)

    def log_message(self, format, *args) -> None:
        logger.debug("fake hub: " + format, *args)

    def do_GET(self):
        self._dispatch()

    def do_HEAD(self):
        self._dispatch()

    def do_POST(self):
        self._dispatch()

    def do_DELETE(self):
        self._dispatch()

    # -- plumbing ------------------------------------------------------------------------

    def _dispatch(self) -> None:
        split = urlsplit(self.path)
        self.query = {k: v[-1] for k, v in parse_qs(split.query).items()}
        body = self._read_body()
        try:
            self._route(split.path, body)
        except HubError as error:
            headers = {}
            if error.code:
                headers["X-Error-Code"] = error.code
            if error.commit:
                headers["X-Repo-Commit"] = error.commit
            if error.retry_after is not None:
                headers["Retry-After"] = str(error.retry_after)
            headers["X-Error-Message"] = error.message
            self._send_json(error.status, {"error": error.message}, headers)
        except Exception as error:  # a bug in the fixture must surface as a 500, not a hang
            logger.exception("fake hub handler crashed")
            self._send_json(500, {"error": f"fake hub crashed: {type(error).__name__}: {error}"})

    def _read_body(self) -> bytes:
        if self.headers.get("Transfer-Encoding", "").lower() == "chunked":
            chunks = []
            while size := int(self.rfile.readline().split(b";")[0].strip() or b"0", 16):
                chunks.append(self.rfile.read(size))
                self.rfile.readline()
            while self.rfile.readline() not in (b"\r\n", b"\n", b""):
                pass  # trailers
            return b"".join(chunks)
        return self.rfile.read(int(self.headers.get("Content-Length") or 0))

    def _send(
        self, status: int, body: bytes, content_type: str, headers: dict | None = None, length: int | None = None
    ) -> None:
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(body) if length is None else length))
        for key, value in (headers or {}).items():
            self.send_header(key, value)
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)

    def _send_json(self, status: int, payload, headers: dict | None = None) -> None:
        self._send(status, json.dumps(payload).encode(), "application/json", headers)

    def _require_write_token(self) -> None:
        auth = self.headers.get("Authorization", "")
        if not auth.startswith("Bearer "):
            raise HubError(401, "You must be authenticated to write to the hub")
        if auth[len("Bearer ") :] != self.hub.token:
            raise HubError(401, "Invalid credentials in Authorization header")

    # -- routing -------------------------------------------------------------------------

    def _route(self, path: str, body: bytes) -> None:
        method = self.command
        if path == "/api/repos/create" and method == "POST":
            return self._create_repo(json.loads(body))
        if path == "/api/repos/delete" and method == "DELETE":
            return self._delete_repo(json.loads(body))
        if path == "/api/validate-yaml" and method == "POST":
            return self._validate_yaml(json.loads(body))
        if path == "/api/whoami-v2" and method == "GET":
            return self._whoami()
        if path == "/api/agent-harnesses" and method == "GET":  # huggingface_hub's agent detection
            return self._send_json(200, {"standardEnvVars": [], "harnesses": {}})
        if match := API_REPO_ROUTE.match(path):
            repo_type = match.group(1)[:-1]
            repo = self.hub.store.get_repo(repo_type, f"{unquote(match.group(2))}/{unquote(match.group(3))}")
            return self._repo_api(method, repo, match.group(4) or "", body)
        if (match := RESOLVE_ROUTE.match(path)) and method in ("GET", "HEAD"):
            repo_type = {"datasets": "dataset", "spaces": "space"}.get(match.group(1), "model")
            repo = self.hub.store.get_repo(repo_type, f"{unquote(match.group(2))}/{unquote(match.group(3))}")
            return self._resolve(repo, unquote(match.group(4)), unquote(match.group(5)))
        raise HubError(404, f"Fake hub has no route for {method} {path}")

    def _repo_api(self, method: str, repo: Repo, rest: str, body: bytes) -> None:
        action, _, tail = rest.partition("/")
        if action == "" and method == "GET":
            return self._repo_info(repo, DEFAULT_BRANCH)
        if action == "revision" and method == "GET":
            return self._repo_info(repo, unquote(tail))
        if action == "preupload" and method == "POST":
            return self._preupload(repo, unquote(tail), json.loads(body))
        if action == "commit" and method == "POST":
            return self._commit(repo, unquote(tail), body)
        if action == "tree" and method == "GET":
            revision, _, folder = tail.partition("/")
            return self._tree(repo, unquote(revision), unquote(folder))
        if action == "commits" and method == "GET":
            return self._commits(repo, unquote(tail))
        if action == "refs" and method == "GET":
            return self._refs(repo)
        if action == "tag" and method == "POST":
            self._require_write_token()
            self.hub.store.create_tag(repo, unquote(tail), json.loads(body)["tag"])
            return self._send_json(200, {})
        if action == "tag" and method == "DELETE":
            self._require_write_token()
            self.hub.store.delete_tag(repo, unquote(tail))
            return self._send_json(200, {})
        if action == "branch" and method == "POST":
            self._require_write_token()
            self.hub.store.create_branch(repo, unquote(tail), json.loads(body or b"{}").get("startingPoint"))
            return self._send_json(200, {})
        if action == "branch" and method == "DELETE":
            self._require_write_token()
            self.hub.store.delete_branch(repo, unquote(tail))
            return self._send_json(200, {})
        raise HubError(404, f"Fake hub has no route for {method} /api/.../{rest}")

    # -- endpoints -----------------------------------------------------------------------

    def _create_repo(self, payload: dict) -> None:
        self._require_write_token()
        repo_type = payload.get("type") or "model"
        repo_id = f"{payload.get('organization') or FAKE_USER}/{payload['name']}"
        try:
            repo = self.hub.store.create_repo(repo_type, repo_id, payload.get("visibility") == "private")
        except HubError as error:
            existing = self.hub.store.get_repo(repo_type, repo_id)
            return self._send_json(409, {"error": error.message, "url": self.hub.repo_url(existing)})
        self._send_json(200, {"url": self.hub.repo_url(repo), "name": repo_id, "id": repo_id})

    def _delete_repo(self, payload: dict) -> None:
        self._require_write_token()
        repo_id = f"{payload.get('organization') or FAKE_USER}/{payload['name']}"
        self.hub.store.delete_repo(payload.get("type") or "model", repo_id)
        self._send_json(200, {})

    def _validate_yaml(self, payload: dict) -> None:
        """Check the card's YAML header parses to a mapping, as the hub's validator does first."""
        content = payload.get("content", "")
        match = re.match(r"^---\s*\n(.*?)\n---\s*\n", content, re.DOTALL)
        if match is None:
            return self._send_json(200, {"errors": [], "warnings": ["no metadata header"]})
        try:
            metadata = yaml.safe_load(match.group(1))
        except yaml.YAMLError as error:
            return self._send(400, f"Invalid YAML in card metadata: {error}".encode(), "text/plain")
        if metadata is not None and not isinstance(metadata, dict):
            return self._send(400, b"Card metadata must be a YAML mapping", "text/plain")
        self._send_json(200, {"errors": [], "warnings": []})

    def _whoami(self) -> None:
        self._require_write_token()
        self._send_json(200, {"type": "user", "name": FAKE_USER, "auth": {"type": "access_token"}})

    def _repo_info(self, repo: Repo, revision: str) -> None:
        commit = repo.resolve(revision)
        self._send_json(
            200,
            {
                "id": repo.repo_id,
                "author": repo.repo_id.split("/")[0],
                "sha": commit.oid,
                "private": repo.private,
                "createdAt": repo.created_at,
                "lastModified": commit.date,
                "tags": [],
                "downloads": 0,
                "likes": 0,
                "siblings": [{"rfilename": path} for path in sorted(commit.files)],
            },
        )

    def _preupload(self, repo: Repo, revision: str, payload: dict) -> None:
        self._require_write_token()
        files = repo.resolve(revision).files if revision in repo.branches else {}
        answer = [
            {"path": f["path"], "uploadMode": "regular", "shouldIgnore": False, "oid": files.get(f["path"])}
            for f in payload["files"]
        ]
        self._send_json(200, {"files": answer, "commitOid": repo.branches.get(revision)})

    def _commit(self, repo: Repo, branch: str, body: bytes) -> None:
        self._require_write_token()
        if self.hub.fail_commits:
            # Retry-After: 0 keeps the client's retries (5 for upload_folder) at ~1 s each.
            raise HubError(500, "Internal Error - the fake hub was told to fail commits", retry_after=0)
        if self.query.get("create_pr"):
            raise HubError(400, "The fake hub does not support pull requests")
        header, additions, deletions = {}, {}, []
        for line in body.splitlines():
            if not line.strip():
                continue
            item = json.loads(line)
            key, value = item["key"], item["value"]
            if key == "header":
                header = value
            elif key == "file":
                if value.get("encoding") != "base64":
                    raise HubError(400, f"Unsupported encoding {value.get('encoding')!r} for {value['path']}")
                additions[value["path"]] = base64.b64decode(value["content"])
            elif key in ("deletedFile", "deletedFolder"):
                path = value["path"]
                deletions.append(path.rstrip("/") + "/" if key == "deletedFolder" else path)
            else:
                raise HubError(400, f"The fake hub only accepts inline files, got a {key!r} operation")
        commit = self.hub.store.commit(
            repo,
            branch,
            header.get("summary", ""),
            header.get("description", ""),
            additions,
            deletions,
            parent_commit=header.get("parentCommit"),
        )
        self._send_json(
            200,
            {
                "commitUrl": f"{self.hub.repo_url(repo)}/commit/{commit.oid}",
                "commitOid": commit.oid,
                "pullRequestUrl": None,
            },
        )

    def _tree(self, repo: Repo, revision: str, folder: str) -> None:
        files = repo.resolve(revision).files
        prefix = folder.rstrip("/") + "/" if folder else ""
        recursive = self.query.get("recursive", "").lower() in ("1", "true")
        under = {p: oid for p, oid in files.items() if p.startswith(prefix)}
        if folder and not under:
            raise HubError(404, f"{folder} does not exist on {revision}", code="EntryNotFound")
        entries, folders = [], set()
        for path, oid in sorted(under.items()):
            parts = path[len(prefix) :].split("/")
            depth = len(parts) if recursive else 1
            for i in range(1, min(depth, len(parts) - 1) + 1):
                folders.add(prefix + "/".join(parts[:i]))
            if recursive or len(parts) == 1:
                size = self.hub.store.blob_path(oid).stat().st_size
                entries.append({"type": "file", "oid": oid, "size": size, "path": path})
        entries += [{"type": "directory", "oid": "0" * 40, "size": 0, "path": d} for d in sorted(folders)]
        self._send_json(200, entries)

    def _commits(self, repo: Repo, revision: str) -> None:
        self._send_json(
            200,
            [
                {
                    "id": c.oid,
                    "title": c.title,
                    "message": c.message,
                    "date": c.date,
                    "authors": [{"user": FAKE_USER}],
                }
                for c in repo.history(revision)
            ],
        )

    def _refs(self, repo: Repo) -> None:
        def refs(names: dict[str, str], kind: str) -> list[dict]:
            return [{"name": n, "ref": f"refs/{kind}/{n}", "targetCommit": oid} for n, oid in sorted(names.items())]

        payload = {"branches": refs(repo.branches, "heads"), "tags": refs(repo.tags, "tags"), "converts": []}
        if self.query.get("include_prs"):
            payload["pullRequests"] = []
        self._send_json(200, payload)

    def _resolve(self, repo: Repo, revision: str, filename: str) -> None:
        commit = repo.resolve(revision)
        oid = commit.files.get(filename)
        if oid is None:
            raise HubError(404, f"Entry not found: {filename}", code="EntryNotFound", commit=commit.oid)
        blob = self.hub.store.blob_path(oid)
        headers = {"ETag": f'"{oid}"', "X-Repo-Commit": commit.oid, "Accept-Ranges": "none"}
        # HEAD answers the file's real length with no body: the client checks its download against it.
        content = blob.read_bytes() if self.command == "GET" else b""
        self._send(200, content, "application/octet-stream", headers, length=blob.stat().st_size)
