# Error of an image against a reference (MSE, relative MSE, MAE, non-finite pixels) and the
# per-pixel bias of its mean over frames; its own plugin library ErrorMeasure.so.
add_render_pass(ErrorMeasure ErrorMeasure.cpp)
