"""A value with its standard uncertainty, and how to print one."""
import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Estimate:
    value: float
    err: float

    @property
    def ok(self):
        return math.isfinite(self.value)

    def __str__(self):
        return format_pm(self.value, self.err)

    def to_json(self):
        return {"value": json_number(self.value), "err": json_number(self.err)}


NAN = Estimate(math.nan, math.nan)


def json_number(x):
    """A float for JSON: None (null) when there is no number."""
    x = float(x)
    return x if math.isfinite(x) else None


def format_pm(value, err):
    """'value ± err' with the error to two significant figures; 'n/a' without a value."""
    if not math.isfinite(value):
        return "n/a"
    if not math.isfinite(err) or err <= 0.0:
        return f"{value:.4g}"
    digits = 1 - math.floor(math.log10(err))
    if abs(value) >= 1e5 or abs(value) < 1e-3:
        exponent = math.floor(math.log10(abs(value))) if value != 0.0 else 0
        scale = 10.0 ** exponent
        d = max(digits + exponent, 0)
        return f"({value / scale:.{d}f} ± {err / scale:.{d}f})e{exponent}"
    d = max(digits, 0)
    return f"{value:.{d}f} ± {err:.{d}f}"
