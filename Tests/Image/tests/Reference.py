# scripts/graphs/Reference.py on the Cornell box: 4 frames of 64 light samples per pixel,
# accumulated. Deterministic like DirectLighting (its samples are a fixed function of seed,
# frame and pixel), so the tolerance only absorbs float rounding another CPU could change.
IMAGE_TEST = {
    "graph": "scripts/graphs/Reference.py",
    "scene": "Scenes/CornellBox.gltf",
    "width": 64,
    "height": 64,
    "frames": 4,
    "outputs": {
        "AccumulatePass.output": {"metric": "relmse", "tolerance": 1e-10},
    },
}
