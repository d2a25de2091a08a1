"""Shards from Python: merging and searching several databases as one, against the CLI."""

import pytest

import topomatch


def test_shards_merge_and_search_as_the_cli(tmp_path, collection, cli_json):
    files = sorted(collection.glob("*.off"))
    a, b, merged = tmp_path / "a.db", tmp_path / "b.db", tmp_path / "merged.db"
    topomatch.index(a, files[::2], descriptor="mrg", rnum=4)
    topomatch.index(b, files[1::2], descriptor="mrg", rnum=4)
    summary = topomatch.merge(merged, [a, b])
    assert summary["written"] == len(files) and summary["conflicts"] == [] and summary["damaged"] == []
    again = topomatch.merge(merged, [a, b])
    assert again["written"] == 0 and again["unchanged"] == len(files)
    query = str(files[0])
    over_shards = topomatch.search([a, b], query, k=5)
    assert over_shards["database"] == [str(a), str(b)]
    assert [(h["name"], h["similarity"]) for h in over_shards["results"]] == [
        (h["name"], h["similarity"]) for h in topomatch.search(merged, query, k=5)["results"]
    ]
    assert over_shards["results"] == cli_json("search", query, "--db", a, "--db", b, "-k", "5", "--json")["results"]
    other = tmp_path / "other.db"
    topomatch.index(other, files[:1], descriptor="mrg", rnum=5)
    with pytest.raises(topomatch.DatabaseError, match="rnum 5 vs 4"):
        topomatch.merge(merged, [a, other])
