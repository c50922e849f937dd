"""Sweep distributions: parsed from text, drawn reproducibly, each key on its own stream."""

import numpy as np
import pytest

from adaptleg.errors import ConfigurationError
from adaptleg.studies.distributions import (
    Distribution,
    describe,
    draw,
    key_stream,
    parse_distribution,
)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("uniform(0.7, 1.3)", Distribution("uniform", (0.7, 1.3))),
        (" normal( 0 , 2.5 ) ", Distribution("normal", (0.0, 2.5))),
        ("integers(1, 100)", Distribution("integers", (1, 100))),
        ("[20, 45, 70]", Distribution("choice", (20, 45, 70))),
        ("45", Distribution("constant", (45,))),
        ('"fast"', Distribution("constant", ("fast",))),
    ],
)
def test_parse_every_form(text, expected):
    """Each form of --vary is read into its distribution."""
    assert parse_distribution("k", text) == expected


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("uniform(2, 1)", "needs a < b"),
        ("uniform(1)", "takes two finite numbers"),
        ("normal(0, -1)", "s ≥ 0"),
        ("uniform(a, b)", "must be numbers"),
        ("integers(0.5, 3)", "whole numbers"),
        ("[]", "empty list"),
    ],
)
def test_bad_forms_are_one_line(text, message):
    """A malformed distribution names the key and what is allowed."""
    with pytest.raises(ConfigurationError, match=message):
        parse_distribution("payload_lb", text)


def test_describe_parses_back():
    """describe() writes a distribution in the form parse_distribution reads, exactly."""
    for d in (Distribution("uniform", (0.7, 1.3)), Distribution("integers", (1, 2**31 - 1)),
              Distribution("choice", (20, 45.5)), Distribution("normal", (0.1, 1e-3))):  # fmt: skip
        assert parse_distribution("k", describe(d)) == d


def test_same_seed_same_draws_other_seed_other_draws():
    """A key's draws are fixed by (seed, key): equal for equal seeds, different otherwise."""
    d = Distribution("uniform", (0.0, 1.0))
    a = draw(d, key_stream(7, "payload_lb"), 50)
    assert a == draw(d, key_stream(7, "payload_lb"), 50)
    assert a != draw(d, key_stream(8, "payload_lb"), 50)
    assert a != draw(d, key_stream(7, "plant.thigh_mass_scale"), 50)


def test_draws_follow_their_distribution():
    """Uniform within its bounds, integers whole and in range, choices from the list."""
    rng = key_stream(1, "k")
    u = np.array(draw(Distribution("uniform", (0.7, 1.3)), rng, 2000))
    assert u.min() >= 0.7 and u.max() < 1.3 and abs(u.mean() - 1.0) < 0.02
    n = np.array(draw(Distribution("normal", (5.0, 2.0)), rng, 4000))
    assert abs(n.mean() - 5.0) < 0.15 and abs(n.std() - 2.0) < 0.15
    i = draw(Distribution("integers", (3, 6)), rng, 500)
    assert set(i) == {3, 4, 5} and all(isinstance(v, int) for v in i)
    c = draw(Distribution("choice", ("a", "b")), rng, 200)
    assert set(c) == {"a", "b"}
