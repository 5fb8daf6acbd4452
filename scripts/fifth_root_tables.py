"""Print the table of `integrate::fifth_root::inverse_fifth_root` (Rust source).

`python3 scripts/fifth_root_tables.py` prints `FIFTH_ROOTS`, whose row `r` and column `j` hold
`(2^-r / c_j)^(1/5)`, where `c_j = 1 + (j + 1/2)/64` is the centre of the `j`-th of 64
intervals of the mantissa and `1/c_j` is rounded to a double as the Rust `const` rounds it.
Each value is the double nearest to the exact real number: computed with 60 significant
digits by `decimal`, rounded once by `float()` and printed by `repr`, which Rust parses back
to the same double. Only the standard library is used.
"""

from decimal import Decimal, getcontext

getcontext().prec = 60
INTERVALS = 64


def fifth_root(x: Decimal) -> Decimal:
    """x^(1/5) for x > 0."""
    return (x.ln() / 5).exp()


def main() -> None:
    print("const FIFTH_ROOTS: [[f64; INTERVALS]; 5] = [")
    for r in range(5):
        print("    [")
        for j in range(INTERVALS):
            centre = 1.0 + (j + 0.5) / INTERVALS  # exact in binary
            inverse = 1.0 / centre  # rounded as the Rust `const` rounds it
            value = fifth_root(Decimal(inverse) / 2**r)
            print(f"        {float(value)!r},")
        print("    ],")
    print("];")


if __name__ == "__main__":
    main()
