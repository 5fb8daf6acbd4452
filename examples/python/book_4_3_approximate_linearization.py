"""Book §4.3: sinusoid tracking by approximate linearization (eqs. 4.11-4.19), as PNG files.

Usage: python book_4_3_approximate_linearization.py [OUT_DIR]
"""

from _book import main

if __name__ == "__main__":
    main(
        "book-4.3-approximate-linearization",
        "book_4_3",
        [
            "chained_errors",
            "chained_inputs",
            "chained_states",
            "chained_inputs_desired",
            "pose_errors",
            "position",
            "attitude",
            "body_inputs",
            "path_3d",
        ],
        __doc__ or "",
    )
