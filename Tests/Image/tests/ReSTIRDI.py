# scripts/graphs/ReSTIRDI.py on the Cornell box: 16 frames of ReSTIR DI (spatiotemporal reuse,
# Basic bias correction), accumulated and tone mapped. Measured before choosing the
# tolerances: runs with 1, 2 and 3 llvmpipe threads (LP_NUM_THREADS) and repeated runs gave
# bit-identical captures (every metric exactly 0), so the image is reproducible. As for
# DirectLighting, the tolerances only absorb float rounding another CPU or LLVM could
# change: relmse 1e-10 is an RMS relative error of 1e-5 per channel, while one frame less
# measures 4.3e-4.
IMAGE_TEST = {
    "graph": "scripts/graphs/ReSTIRDI.py",
    "scene": "Scenes/CornellBox.gltf",
    "width": 64,
    "height": 64,
    "frames": 16,
    "outputs": {
        "AccumulatePass.output": {"metric": "relmse", "tolerance": 1e-10},
        "ToneMapper.dst": {"metric": "mse", "tolerance": 1e-10},
    },
}
