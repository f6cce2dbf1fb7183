"""Runs one image test: renders it, compares every output with its reference, and exits 0 if
all are within tolerance, 1 otherwise (with the metric value and a heat-map path per failure).

    MOGWAI=build/release/bin/mogwai IMAGECOMPARE=build/release/bin/imagecompare \\
        /usr/bin/python3 Tests/Image/run_image_test.py DirectLighting --output-dir /tmp/image-tests
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import image_test_support as support  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("test", help="test name (Tests/Image/tests/<name>.py) or path")
    parser.add_argument("--output-dir", required=True, help="captures and heat maps are written here")
    args = parser.parse_args()
    mogwai, imagecompare = os.environ.get("MOGWAI"), os.environ.get("IMAGECOMPARE")
    if not mogwai or not imagecompare:
        sys.exit("error: set MOGWAI and IMAGECOMPARE to the runner and the imagecompare tool")

    try:
        test = support.load_test(args.test)
        output_dir = os.path.join(args.output_dir, test["name"])
        captures = support.render(test, mogwai, output_dir)
    except support.ImageTestError as e:
        sys.exit(f"error: {e}")

    failures = 0
    for output, spec in test["outputs"].items():
        metric, tolerance = spec.get("metric", "mse"), spec.get("tolerance", 0.0)
        reference = support.reference_path(test, output)
        if not os.path.exists(reference):
            print(f"FAIL {test['name']} {output}: no reference {reference} "
                  f"(scripts/update_image_references.py {test['name']} writes it)")
            failures += 1
            continue
        heat_map = os.path.join(output_dir, f"{output}.error.png")
        code, value, message = support.compare(imagecompare, captures[output], reference, metric, tolerance, heat_map)
        if code == 0:
            print(f"ok   {test['name']} {output}: {metric} = {value:.6g} <= {tolerance:g}")
        else:
            failures += 1
            print(f"FAIL {test['name']} {output}: {metric} = {value} (tolerance {tolerance:g}); {message}\n"
                  f"     capture {captures[output]}\n     reference {reference}\n     heat map {heat_map}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
