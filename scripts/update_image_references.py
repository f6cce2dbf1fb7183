#!/usr/bin/env python3
"""Regenerates the committed references of the image tests (Tests/Data/images/<Name>/), on
purpose: after a change that is meant to change an image. Renders each named test (all when
none is named) exactly as the test does and copies its captures over the references; then
review the images and commit them with the change that explains them.

    /usr/bin/python3 scripts/update_image_references.py [--build build/release] [Name ...]
"""
import argparse
import os
import shutil
import sys
import tempfile

SOURCE_DIR = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(SOURCE_DIR, "Tests", "Image"))
import image_test_support as support  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("tests", nargs="*", help=f"test names (default: all of {support.test_names()})")
    parser.add_argument("--build", default=os.path.join(SOURCE_DIR, "build", "release"),
                        help="build directory whose bin/mogwai renders (default build/release)")
    args = parser.parse_args()
    mogwai = os.path.join(os.path.abspath(args.build), "bin", "mogwai")
    if not os.path.exists(mogwai):
        sys.exit(f"error: no runner at {mogwai} (build first, or pass --build)")
    names = args.tests or support.test_names()
    unknown = [n for n in names if n not in support.test_names()]
    if unknown:
        sys.exit(f"error: unknown test(s) {unknown}; known: {support.test_names()}")
    with tempfile.TemporaryDirectory() as scratch:
        for name in names:
            try:
                test = support.load_test(name)
                captures = support.render(test, mogwai, os.path.join(scratch, name))
            except support.ImageTestError as e:
                sys.exit(f"error: {name}: {e}")
            for output, capture in captures.items():
                reference = support.reference_path(test, output)
                os.makedirs(os.path.dirname(reference), exist_ok=True)
                shutil.copyfile(capture, reference)
                print(f"{name}: {output} -> {os.path.relpath(reference, SOURCE_DIR)}")


if __name__ == "__main__":
    main()
