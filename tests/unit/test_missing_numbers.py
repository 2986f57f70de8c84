"""A missing number (NaN in the analysis, null in JSON, None for an unset setting): one converter each way."""

import math

import numpy as np

from stickslip.storage import nan_for_none, none_for_nan


def test_every_non_finite_float_becomes_none_inside_containers():
    value = {"a": math.nan, "b": [1.5, np.float64("inf"), (np.nan, 2)], "n": 3, "s": "x"}
    assert none_for_nan(value) == {"a": None, "b": [1.5, None, [None, 2]], "n": 3, "s": "x"}


def test_none_comes_back_as_nan_and_other_values_as_they_were():
    back = nan_for_none({"a": None, "b": [1.5, None], "n": 3})
    assert math.isnan(back["a"]) and math.isnan(back["b"][1])
    assert back["b"][0] == 1.5 and back["n"] == 3 and isinstance(back["n"], int)
    assert nan_for_none(none_for_nan([0.25, math.nan]))[0] == 0.25
