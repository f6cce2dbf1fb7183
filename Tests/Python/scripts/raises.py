# A script whose error surfaces two calls deep: the runner must print the whole traceback.
from falcor import *


def configure_experiment():
    check_settings({"samplesPerPixel": -1})


def check_settings(settings):
    if settings["samplesPerPixel"] < 0:
        raise ValueError("samplesPerPixel must be >= 0 in this experiment")


configure_experiment()
