# scripts/graphs/DirectLighting.py on the Cornell box: 16 frames of 1 light sample per pixel,
# accumulated and tone mapped. DirectLighting's samples are a fixed function of (seed, frame,
# pixel), so the image is reproducible: repeated runs on this machine, and runs with 1, 2 and 7
# llvmpipe threads (LP_NUM_THREADS), gave bit-identical captures (every metric exactly 0).
# The tolerances therefore only absorb float rounding that another CPU or LLVM could change
# (FMA contraction, libm): relmse 1e-10 is an RMS relative error of 1e-5 per channel (about 80
# float ulps), while one frame less measures 3.4e-3 (mse 1.9e-4 tone mapped) and a 0.1 % brightness change
# up to 1e-6.
IMAGE_TEST = {
    "graph": "scripts/graphs/DirectLighting.py",
    "scene": "Scenes/CornellBox.gltf",
    "width": 64,
    "height": 64,
    "frames": 16,
    "outputs": {
        # Radiance: relative, so the bright light and the dark walls weigh alike.
        "AccumulatePass.output": {"metric": "relmse", "tolerance": 1e-10},
        # Display values in [0, 1]: RMS 1e-5, far below one 8-bit step (1/255).
        "ToneMapper.dst": {"metric": "mse", "tolerance": 1e-10},
    },
}
