"""The fake hub's repositories: git-like commits, content-addressed blobs, branches and tags.

A commit is a full snapshot (path -> blob id) plus its parent, so any revision (branch, tag or
commit id) can be listed and downloaded exactly as it was. Blob ids are git blob SHA-1s, the
same ids the real hub returns as ETags and tree `oid`s for regular (non-LFS) files.
"""

from __future__ import annotations

import hashlib
import re
import threading
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path

REPO_TYPES = ("model", "dataset", "space")
COMMIT_ID = re.compile(r"^[0-9a-f]{40}$")
DEFAULT_BRANCH = "main"
# What the real hub puts in every new repo's initial commit (shortened).
INITIAL_GITATTRIBUTES = b"*.safetensors filter=lfs diff=lfs merge=lfs -text\n*.parquet filter=lfs diff=lfs merge=lfs -text\n"


class HubError(Exception):
    """An error the HTTP layer turns into a status code and the hub's `X-Error-Code` header."""

    def __init__(
        self, status: int, message: str, code: str | None = None, commit: str | None = None, retry_after: int | None = None
    ):
        super().__init__(message)
        self.status = status
        self.message = message
        self.code = code
        self.commit = commit  # sent as X-Repo-Commit on EntryNotFound, as the real hub does
        self.retry_after = retry_after  # seconds, sent as Retry-After


def git_blob_id(content: bytes) -> str:
    return hashlib.sha1(b"blob %d\0" % len(content) + content).hexdigest()


def hub_timestamp() -> str:
    return datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%S.%f")[:-3] + "Z"


@dataclass(frozen=True)
class Commit:
    oid: str
    parent: str | None
    title: str
    message: str
    date: str
    files: dict[str, str]  # path in repo -> blob id


@dataclass
class Repo:
    repo_type: str
    repo_id: str
    private: bool
    created_at: str
    commits: dict[str, Commit] = field(default_factory=dict)
    branches: dict[str, str] = field(default_factory=dict)  # name -> commit id
    tags: dict[str, str] = field(default_factory=dict)  # name -> commit id

    def resolve(self, revision: str) -> Commit:
        """Branch, tag or full commit id -> commit (branches win over tags, like the hub)."""
        oid = self.branches.get(revision) or self.tags.get(revision)
        if oid is None and COMMIT_ID.match(revision) and revision in self.commits:
            oid = revision
        if oid is None:
            raise HubError(404, f"Invalid rev id: {revision}", code="RevisionNotFound")
        return self.commits[oid]

    def history(self, revision: str) -> list[Commit]:
        commit: Commit | None = self.resolve(revision)
        out = []
        while commit is not None:
            out.append(commit)
            commit = self.commits.get(commit.parent) if commit.parent else None
        return out


class HubStore:
    """All repositories of the fake hub; blobs live on disk under `root`, the rest in memory."""

    def __init__(self, root: Path):
        self.blob_dir = Path(root) / "blobs"
        self.blob_dir.mkdir(parents=True, exist_ok=True)
        self._repos: dict[tuple[str, str], Repo] = {}
        self._counter = 0
        self.lock = threading.RLock()

    def clear(self) -> None:
        with self.lock:
            self._repos.clear()

    # -- repositories --------------------------------------------------------------------

    def create_repo(self, repo_type: str, repo_id: str, private: bool) -> Repo:
        with self.lock:
            if (repo_type, repo_id) in self._repos:
                raise HubError(409, f"You already created this {repo_type} repo")
            repo = Repo(repo_type=repo_type, repo_id=repo_id, private=private, created_at=hub_timestamp())
            self._repos[(repo_type, repo_id)] = repo
            self.commit(repo, DEFAULT_BRANCH, "initial commit", "", {".gitattributes": INITIAL_GITATTRIBUTES}, [])
            return repo

    def delete_repo(self, repo_type: str, repo_id: str) -> None:
        with self.lock:
            if self._repos.pop((repo_type, repo_id), None) is None:
                raise HubError(404, "Repository not found", code="RepoNotFound")

    def get_repo(self, repo_type: str, repo_id: str) -> Repo:
        with self.lock:
            repo = self._repos.get((repo_type, repo_id))
        if repo is None:
            raise HubError(404, "Repository not found", code="RepoNotFound")
        return repo

    # -- content -------------------------------------------------------------------------

    def put_blob(self, content: bytes) -> str:
        oid = git_blob_id(content)
        path = self.blob_dir / oid
        if not path.exists():
            tmp = path.with_suffix(f".tmp{threading.get_ident()}")
            tmp.write_bytes(content)
            tmp.replace(path)
        return oid

    def blob_path(self, oid: str) -> Path:
        return self.blob_dir / oid

    def commit(
        self,
        repo: Repo,
        branch: str,
        title: str,
        message: str,
        additions: dict[str, bytes],
        deletions: list[str],
        parent_commit: str | None = None,
    ) -> Commit:
        """Apply deletions (a path ending in '/' deletes a folder) then additions on top of `branch`."""
        with self.lock:
            head_oid = repo.branches.get(branch)
            if head_oid is None and repo.branches:
                raise HubError(404, f"Invalid rev id: {branch}", code="RevisionNotFound")
            if parent_commit is not None and parent_commit != head_oid:
                raise HubError(412, f"Parent commit {parent_commit} is not the head of {branch} ({head_oid})")
            files = dict(repo.commits[head_oid].files) if head_oid else {}
            for path in deletions:
                doomed = [p for p in files if p.startswith(path)] if path.endswith("/") else [path]
                if not doomed or any(p not in files for p in doomed):
                    raise HubError(404, f"A file with this name doesn't exist: {path}", code="EntryNotFound")
                for p in doomed:
                    del files[p]
            for path, content in additions.items():
                files[path] = self.put_blob(content)
            self._counter += 1
            seed = f"{head_oid}\n{title}\n{message}\n{sorted(files.items())}\n{self._counter}"
            commit = Commit(
                oid=hashlib.sha1(seed.encode()).hexdigest(),
                parent=head_oid,
                title=title,
                message=message,
                date=hub_timestamp(),
                files=files,
            )
            repo.commits[commit.oid] = commit
            repo.branches[branch] = commit.oid
            return commit

    # -- refs ----------------------------------------------------------------------------

    def create_tag(self, repo: Repo, revision: str, tag: str) -> None:
        with self.lock:
            commit = repo.resolve(revision)
            if tag in repo.tags:
                raise HubError(409, f"Tag {tag} already exists")
            repo.tags[tag] = commit.oid

    def delete_tag(self, repo: Repo, tag: str) -> None:
        with self.lock:
            if repo.tags.pop(tag, None) is None:
                raise HubError(404, f"Invalid rev id: {tag}", code="RevisionNotFound")

    def create_branch(self, repo: Repo, branch: str, starting_point: str | None) -> None:
        with self.lock:
            if branch in repo.branches:
                raise HubError(409, f"Reference refs/heads/{branch} already exists")
            repo.branches[branch] = repo.resolve(starting_point or DEFAULT_BRANCH).oid

    def delete_branch(self, repo: Repo, branch: str) -> None:
        with self.lock:
            if branch == DEFAULT_BRANCH:
                raise HubError(403, "Cannot delete the default branch")
            if repo.branches.pop(branch, None) is None:
                raise HubError(404, f"Invalid rev id: {branch}", code="RevisionNotFound")
