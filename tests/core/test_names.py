"""Tests for identifiers and unique names (vrz_cli.core.names)."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vrz_cli.core.names import first_claims, make_identifier, unique_names, valid_identifier


@pytest.mark.parametrize(
    ("text", "expected"),
    [("", "_"), ("1abc", "_abc"), ("Left Arm", "Left_Arm"), ("mixamorig:Hips", "mixamorig_Hips"), ("aé", "a__"), ("_x9", "_x9")],
)
def test_valid_identifier_examples(text, expected):
    assert valid_identifier(text) == expected


@settings(max_examples=500, deadline=None)
@given(st.text(max_size=12))
def test_valid_identifier_matches_openusd(text):
    from pxr import Tf  # usd-core is a dependency, never a reason to skip

    assert valid_identifier(text) == Tf.MakeValidIdentifier(text)


def test_make_identifier_prefixes_a_leading_non_letter():
    assert make_identifier("01_01", "clip_") == "clip_01_01"
    assert make_identifier("", "clip_") == "clip_"
    assert make_identifier("walk", "clip_") == "walk"


def test_unique_names_suffixes_repeats_and_shares_taken():
    taken: set[str] = set()
    assert unique_names(["a", "a", "b", "a"], taken) == ["a", "a_2", "b", "a_3"]
    assert unique_names(["a"], taken) == ["a_4"]
    assert taken == {"a", "a_2", "a_3", "a_4", "b"}


def test_unique_names_can_avoid_the_other_bases():
    assert unique_names(["a", "a", "a_2"]) == ["a", "a_2", "a_2_2"]
    assert unique_names(["a", "a", "a_2"], avoid_bases=True) == ["a", "a_3", "a_2"]


@given(st.lists(st.sampled_from(["a", "a_2", "b", "a_3", ""]), max_size=12), st.booleans())
def test_unique_names_are_distinct(bases, avoid_bases):
    result = unique_names(bases, avoid_bases=avoid_bases)
    assert len(result) == len(bases)
    assert len(set(result)) == len(result)


def test_first_claims_blanks_later_repeats():
    assert first_claims(["l_hip", "", "l_hip", "r_hip", ""]) == ("l_hip", "", "", "r_hip", "")
