# Falcor scripts end with exit(); a non-zero code must become the runner's exit code.
from falcor import *
exit(3)
