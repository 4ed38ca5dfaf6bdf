"""Which of cosmic-ray's operators make a mutant: the slips a person makes, not every rewrite.

cosmic-ray replaces each binary operator by every other (``+`` by ``<<``, ``|``, ...) and each
comparison by every other; most of those crash on the first call and only inflate the score. These
are the swaps that still run and could pass review.
"""

from __future__ import annotations

SWAPS = {
    "ReplaceBinaryOperator": ["Add_Sub", "Sub_Add", "Mul_Div", "Div_Mul", "FloorDiv_Div",
                              "Pow_Mul", "Mod_FloorDiv"],
    "ReplaceComparisonOperator": ["Lt_LtE", "LtE_Lt", "Gt_GtE", "GtE_Gt", "Lt_Gt", "Gt_Lt",
                                  "LtE_GtE", "GtE_LtE", "Eq_NotEq", "NotEq_Eq", "Is_IsNot",
                                  "IsNot_Is"],
    "ReplaceUnaryOperator": ["USub_UAdd", "Delete_Not", "Delete_USub"],
}  # fmt: skip

SINGLE = ["AddNot", "ReplaceTrueWithFalse", "ReplaceFalseWithTrue", "ReplaceAndWithOr",
          "ReplaceOrWithAnd", "NumberReplacer", "ZeroIterationForLoop",
          "ReplaceBreakWithContinue", "ReplaceContinueWithBreak", "ExceptionReplacer"]  # fmt: skip

OPERATORS = tuple(
    [f"core/{family}_{swap}" for family, swaps in SWAPS.items() for swap in swaps]
    + [f"core/{name}" for name in SINGLE]
)
