"""Book §4.4: sinusoid tracking by dynamic feedback linearization (eqs. 4.20-4.34), as PNG.

Usage: python book_4_4_dynamic_feedback.py [OUT_DIR]
"""

from _book import main

if __name__ == "__main__":
    main(
        "book-4.4-dynamic-feedback",
        "book_4_4",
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
