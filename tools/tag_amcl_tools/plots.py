"""What the tools' figures share: pyplot on the Agg backend, and a map_server
map drawn under the paths the way map_server thresholds it (free / unknown /
occupied), so a path that runs through walls is easy to spot.

matplotlib is imported when a figure is drawn, not with this module: the
experiments import it to read CSVs too."""

import os

import numpy as np
import yaml

from tag_amcl_tools import InputFileError

FREE_GREY, UNKNOWN_GREY, OCCUPIED_GREY = 1.0, 0.8, 0.3
MAP_KEYS = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh")


def pyplot():
    """matplotlib.pyplot drawing into files only (no display needed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save_figure(fig, path, dpi=None):
    """Lays the figure out, writes it (dpi None: the figure's own) and frees it."""
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    pyplot().close(fig)


def load_map(yaml_path):
    """Return (grey image in [0, 1], resolution, origin x, y, yaw) of a map_server map."""
    import matplotlib.image
    try:
        with open(yaml_path) as yaml_file:
            spec = yaml.safe_load(yaml_file)
    except OSError as error:
        raise InputFileError(f"{yaml_path}: cannot read ({error.strerror})") from error
    except yaml.YAMLError as error:
        raise InputFileError(f"{yaml_path}: not valid YAML") from error
    missing = [key for key in MAP_KEYS if not isinstance(spec, dict) or key not in spec]
    if missing:
        raise InputFileError(f"{yaml_path}: missing key(s) {', '.join(missing)}")
    try:
        resolution = float(spec["resolution"])
        origin_x, origin_y, origin_yaw = (float(value) for value in spec["origin"])
        occupied_thresh, free_thresh = float(spec["occupied_thresh"]), float(spec["free_thresh"])
    except (TypeError, ValueError) as error:
        raise InputFileError(f"{yaml_path}: resolution, origin [x, y, yaw] and "
                             "thresholds must be numbers") from error

    image_path = os.path.join(os.path.dirname(os.path.abspath(yaml_path)), spec["image"])
    try:
        pixels = matplotlib.image.imread(image_path)
    except (OSError, ValueError) as error:
        raise InputFileError(f"{image_path}: cannot read map image ({error})") from error
    occupancy = _occupancy(pixels, bool(spec["negate"]))
    grey = np.full(occupancy.shape, UNKNOWN_GREY)
    grey[occupancy > occupied_thresh] = OCCUPIED_GREY
    grey[occupancy < free_thresh] = FREE_GREY
    return grey, resolution, origin_x, origin_y, origin_yaw


def _occupancy(pixels, negate):
    """Occupancy probability per pixel as map_server computes it (dark = occupied)."""
    if np.issubdtype(pixels.dtype, np.integer):
        pixels = pixels / np.iinfo(pixels.dtype).max
    if pixels.ndim == 3:  # map_server averages the colour channels and ignores alpha
        pixels = pixels[..., :3].mean(axis=2)
    return pixels if negate else 1.0 - pixels


def draw_map(axes, grey, resolution, origin_x, origin_y, origin_yaw):
    """The origin is the lower-left pixel's corner and the image's first row is the top."""
    import matplotlib.transforms
    height, width = grey.shape
    extent = (origin_x, origin_x + width * resolution, origin_y, origin_y + height * resolution)
    image = axes.imshow(grey, cmap="gray", vmin=0.0, vmax=1.0, origin="upper", extent=extent,
                        interpolation="nearest")
    if origin_yaw:
        rotation = matplotlib.transforms.Affine2D().rotate_around(origin_x, origin_y, origin_yaw)
        image.set_transform(rotation + axes.transData)
    return extent
