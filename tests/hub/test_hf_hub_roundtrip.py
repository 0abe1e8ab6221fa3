"""huggingface_hub's real client against the fake hub: uploads, downloads, refs and errors."""

from __future__ import annotations

import logging
from pathlib import Path

import pytest
from huggingface_hub import HfApi, ModelCard, hf_hub_download, snapshot_download
from huggingface_hub.errors import (
    EntryNotFoundError,
    HfHubHTTPError,
    RepositoryNotFoundError,
    RevisionNotFoundError,
)


def _write_tree(root: Path, files: dict[str, bytes]) -> Path:
    for rel, content in files.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_bytes(content)
    return root


def _read_tree(root: Path) -> dict[str, bytes]:
    return {
        p.relative_to(root).as_posix(): p.read_bytes()
        for p in root.rglob("*")
        if p.is_file() and ".cache" not in p.relative_to(root).parts and p.name != ".gitattributes"
    }


FILES_V1 = {
    "config.json": b'{"type": "demo", "dim": 3}',
    "model.safetensors": bytes(range(256)) * 40,
    "sub/dir/notes.md": b"# notes\n",
}


def test_upload_folder_then_file_and_snapshot_downloads_are_identical(hub, tmp_path):
    api = HfApi()
    repo_url = api.create_repo("user/roundtrip")
    assert repo_url.repo_id == "user/roundtrip"
    folder = _write_tree(tmp_path / "src", FILES_V1)

    commit = api.upload_folder(repo_id="user/roundtrip", folder_path=folder, commit_message="add files")

    assert sorted(api.list_repo_files("user/roundtrip")) == sorted([".gitattributes", *FILES_V1])
    assert api.repo_info("user/roundtrip").sha == commit.oid
    one = hf_hub_download("user/roundtrip", "sub/dir/notes.md", cache_dir=tmp_path / "cache1")
    assert Path(one).read_bytes() == FILES_V1["sub/dir/notes.md"]
    snapshot = snapshot_download("user/roundtrip", cache_dir=tmp_path / "cache2")
    assert _read_tree(Path(snapshot)) == FILES_V1
    assert Path(snapshot).name == commit.oid  # the cache keys the snapshot on the hub's commit id


def test_reuploading_unchanged_files_makes_no_commit(hub, tmp_path):
    api = HfApi()
    api.create_repo("user/same")
    folder = _write_tree(tmp_path / "src", FILES_V1)
    first = api.upload_folder(repo_id="user/same", folder_path=folder)

    second = api.upload_folder(repo_id="user/same", folder_path=folder)

    assert second.oid == first.oid
    assert len(api.list_repo_commits("user/same")) == 2  # initial commit + the one upload


def test_tags_branches_and_revision_downloads(hub, tmp_path):
    api = HfApi()
    api.create_repo("user/revs", repo_type="dataset")
    first = api.upload_folder(repo_id="user/revs", repo_type="dataset", folder_path=_write_tree(tmp_path / "a", FILES_V1))
    api.create_tag("user/revs", tag="v3.0", repo_type="dataset")
    api.upload_file(repo_id="user/revs", repo_type="dataset", path_or_fileobj=b'{"dim": 4}', path_in_repo="config.json")
    api.create_branch("user/revs", branch="old", revision="v3.0", repo_type="dataset")

    def config_at(revision):
        path = hf_hub_download("user/revs", "config.json", repo_type="dataset", revision=revision, cache_dir=tmp_path / "c")
        return Path(path).read_bytes()

    assert config_at("main") == b'{"dim": 4}'
    assert config_at("v3.0") == FILES_V1["config.json"]
    assert config_at("old") == FILES_V1["config.json"]
    assert config_at(first.oid) == FILES_V1["config.json"]
    refs = api.list_repo_refs("user/revs", repo_type="dataset")
    assert {t.name: t.target_commit for t in refs.tags} == {"v3.0": first.oid}
    assert sorted(b.name for b in refs.branches) == ["main", "old"]

    with pytest.raises(HfHubHTTPError) as already:
        api.create_tag("user/revs", tag="v3.0", repo_type="dataset")
    assert already.value.response.status_code == 409
    api.delete_tag("user/revs", tag="v3.0", repo_type="dataset")
    with pytest.raises(RevisionNotFoundError):
        api.delete_tag("user/revs", tag="v3.0", repo_type="dataset")
    assert api.list_repo_refs("user/revs", repo_type="dataset").tags == []


def test_missing_repo_file_and_revision_raise_the_clients_specific_errors(hub, tmp_path):
    api = HfApi()
    api.create_repo("user/present")
    api.upload_file(repo_id="user/present", path_or_fileobj=b"x", path_in_repo="a.txt")

    with pytest.raises(RepositoryNotFoundError):
        api.repo_info("user/absent")
    with pytest.raises(RepositoryNotFoundError):
        hf_hub_download("user/absent", "a.txt", cache_dir=tmp_path)
    with pytest.raises(EntryNotFoundError):
        hf_hub_download("user/present", "b.txt", cache_dir=tmp_path)
    with pytest.raises(RevisionNotFoundError):
        hf_hub_download("user/present", "a.txt", revision="no-such-branch", cache_dir=tmp_path)
    assert api.file_exists("user/present", "a.txt") and not api.file_exists("user/present", "b.txt")


def test_a_commit_answered_with_500_raises_and_changes_nothing(hub, tmp_path):
    api = HfApi()
    api.create_repo("user/flaky")
    before = api.repo_info("user/flaky").sha
    hub.server.fail_commits = True

    with pytest.raises(HfHubHTTPError) as failure:
        api.upload_file(repo_id="user/flaky", path_or_fileobj=b"data", path_in_repo="w.bin")

    assert failure.value.response.status_code == 500
    assert "fail commits" in str(failure.value)
    assert api.repo_info("user/flaky").sha == before
    hub.server.fail_commits = False
    api.upload_file(repo_id="user/flaky", path_or_fileobj=b"data", path_in_repo="w.bin")
    assert "w.bin" in api.list_repo_files("user/flaky")


def test_writes_need_the_token_and_no_log_line_holds_it(hub, caplog):
    caplog.set_level(logging.DEBUG)
    with pytest.raises(HfHubHTTPError) as refused:
        HfApi(token="hf_wrongToken").create_repo("user/nope")
    assert refused.value.response.status_code == 401
    HfApi().create_repo("user/yes")
    HfApi().upload_file(repo_id="user/yes", path_or_fileobj=b"1", path_in_repo="f")

    assert any("POST /api/repos/create -> 200" in line for line in hub.server.request_log)
    logged = "\n".join(hub.server.request_log) + caplog.text
    assert hub.token not in logged and "hf_wrongToken" not in logged


def test_model_card_validation_at_the_fixed_public_address_reaches_the_fake_hub(hub):
    # validate() posts to https://huggingface.co/api/validate-yaml; only the redirect brings it here.
    ModelCard("---\nlicense: apache-2.0\ntags: [robotics]\n---\n# Card\n").validate()
    assert hub.server.request_log == ["POST /api/validate-yaml -> 200"]
