"""Book §4.5: point stabilization by time-varying feedback in power form (eqs. 4.35-4.45).

The chained variables and inputs go to zero; there is no reference (the target is the origin).

Usage: python book_4_5_point_stabilization.py [OUT_DIR]
"""

from _book import main

if __name__ == "__main__":
    main(
        "book-4.5-point-stabilization",
        "book_4_5",
        ["chained_states", "chained_inputs", "position", "attitude", "body_inputs", "path_3d"],
        __doc__ or "",
    )
