"""The object's silhouette from a hand-camera image, from pixels only. No rclpy.

1. Score every pixel for "object, not table": its height above the table from the depth
   image, or (no depth) its colour distance from the table colour, estimated from the
   image border (so it holds for any object colour and lighting that leave the object
   distinguishable from the table).
2. Threshold (depth: a height; colour: Otsu with a floor), open against sensor noise,
   keep the largest connected component, check it (no object, cut by the border).
3. Resample the score onto a metric top-view grid of the table plane at the object's top
   height (orthographic, independent of the camera's yaw), threshold it half-way between
   table and object, fill holes: every metric quantity comes from this grid. Moments give
   the centre of area and the least-inertia axis; an iso-contour at sub-cell precision
   gives the contour, simplified into straight segments.
"""

import dataclasses
import math

import cv2
import numpy as np
from scipy import ndimage

# imported by name at start, not through skimage's lazy loader: that imports
# skimage.measure's modules at their first use, inside the first observation (seconds on a
# loaded machine: the vision nodes of a fleet missed their heartbeats)
from skimage.measure import find_contours

from grasp_common.angles import wrap_half_turn

STATUS_OK, STATUS_NO_OBJECT, STATUS_CUT_BY_BORDER, STATUS_BAD_IMAGE = 0, 1, 2, 3


MAX_VIEW_EXTENT = 1.0  # m: a part's top view is far smaller; bounds the top-view grid


@dataclasses.dataclass
class SilhouetteParameters:
    method: str = 'auto'  # auto (depth if given), depth, colour
    height_threshold: float = 0.003  # m above the table: object (depth method)
    colour_min_contrast: float = 25.0  # grey levels: the lowest colour threshold
    table_height: float = 0.0  # m, the table plane
    object_height: float = 0.01  # m, top height assumed without depth
    min_area_px: int = 80  # smaller components are noise
    resolution: float = 0.0005  # m per cell of the metric grid, at the finest
    cells_per_pixel: float = 2.0  # the grid no finer than this many cells across a pixel's
    # footprint on the object's top plane: finer cells add no information and cost with their
    # square (320x240 at 0.40 m: 0.69 mm cells; 640x480 up to 0.58 m: 0.5 mm); 0: resolution
    contour_tolerance: float = 0.0005  # m, straight-segment simplification
    open_px: int = 3  # opening kernel against speckle noise
    direction_tolerance: float = 0.001  # m: offsets that give the axis its direction
    base_fraction: float = 0.15  # of the object's pixels: the lowest 2 mm height band this full is
    # its low parts' top (depth; side walls seen in perspective are thinner)


@dataclasses.dataclass
class Silhouette:
    status: int
    message: str
    mask_px: np.ndarray = None  # bool (h, w) in the image
    centroid_px: tuple = (0.0, 0.0)  # (u, v)
    axis_angle_px: float = 0.0  # rad, image frame (u right, v down)
    area_px: float = 0.0
    bbox_px: tuple = (0, 0, 0, 0)  # u, v, width, height
    contour_px: np.ndarray = None  # (n, 2) polygon in pixels
    grid: np.ndarray = None  # bool metric top-view mask, rows along y
    grid_origin: tuple = (0.0, 0.0)  # table (x, y) of cell [0, 0]'s centre
    resolution: float = 0.0
    top_height: float = 0.0  # m, plane the silhouette lies in
    centroid: np.ndarray = None  # (x, y) centre of area, table frame
    axis_angle: float = 0.0  # rad in (-pi, pi]: the least-inertia axis, directed (see below)
    area: float = 0.0  # m^2
    major_length: float = 0.0  # m
    minor_length: float = 0.0
    contour: np.ndarray = None  # (n, 2) closed polygon (last != first), table frame
    occluded_area: float = 0.0  # m^2 next to the silhouette hidden by its taller parts
    view_point: np.ndarray = None  # (x, y) over the tall parts: look from there to see around them

    @property
    def ok(self):
        return self.status in (STATUS_OK, STATUS_CUT_BY_BORDER) and self.centroid is not None

    def cell_centres(self):
        return cell_centres(self.grid_origin, self.resolution, *np.nonzero(self.grid))


def cell_centres(origin, resolution, rows, cols):
    """Table (x, y) of the grid cells at ``rows``, ``cols`` (cell [0, 0] at ``origin``)."""
    return np.column_stack([origin[0] + cols * resolution, origin[1] + rows * resolution])


def second_moments_axis(points):
    """Least-inertia axis angle of a point set (image moments)."""
    return _centred_axis(points - points.mean(axis=0))


def _centred_axis(centred):
    """:func:`second_moments_axis` of points less their mean."""
    mu20 = np.mean(centred[:, 0] ** 2)
    mu02 = np.mean(centred[:, 1] ** 2)
    mu11 = np.mean(centred[:, 0] * centred[:, 1])
    return wrap_half_turn(0.5 * math.atan2(2 * mu11, mu20 - mu02))


def check_image(rgb, camera):
    """Why an image cannot be used, or '' if it can."""
    if rgb is None or rgb.size == 0:
        return 'empty image'
    if rgb.ndim != 3 or rgb.shape[2] != 3:
        return f'expected an RGB image, got shape {rgb.shape}'
    if rgb.shape[:2] != (camera.height, camera.width):
        return (
            f'image is {rgb.shape[1]}x{rgb.shape[0]}, '
            f'camera_info says {camera.width}x{camera.height}'
        )
    if int(rgb.max()) < 10:
        return 'black image'
    if not camera.valid():
        return 'invalid camera model'
    return ''


def score_image(rgb, depth, camera, params):
    """Per-pixel object score and the threshold that separates it from the table."""
    use_depth = depth is not None and params.method in ('auto', 'depth')
    if params.method == 'depth' and depth is None:
        raise ValueError('method depth needs a depth image')
    if use_depth:
        finite = np.isfinite(depth)
        if finite.all():  # a simulated or filled depth image: no copy without the NaNs
            height = camera.heights_from_depth(depth)
            height -= params.table_height
            height[depth <= 0] = 0.0
        else:
            height = camera.heights_from_depth(np.where(finite, depth, 0.0))
            height -= params.table_height
            height[~finite | (depth <= 0)] = 0.0
        return height.astype(np.float32), params.height_threshold, True
    border = np.concatenate([rgb[0], rgb[-1], rgb[:, 0], rgb[:, -1]]).astype(np.float32)
    table = np.median(border, axis=0)
    score = np.linalg.norm(rgb.astype(np.float32) - table, axis=2)
    blurred = cv2.GaussianBlur(score, (3, 3), 0)
    otsu, _ = cv2.threshold(
        np.clip(blurred, 0, 255).astype(np.uint8), 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU
    )
    return blurred, max(float(otsu), params.colour_min_contrast), False


def extract(rgb, depth, camera, params=None):
    """The :class:`Silhouette` of the object in an image (with status)."""
    params = params or SilhouetteParameters()
    problem = check_image(rgb, camera)
    if problem:
        return Silhouette(STATUS_BAD_IMAGE, problem)
    if depth is not None and depth.shape != rgb.shape[:2]:
        return Silhouette(STATUS_BAD_IMAGE, 'depth image size differs from the colour image')
    score, threshold, from_depth = score_image(rgb, depth, camera, params)
    mask = (score > threshold).astype(np.uint8)
    # The opening and the components on the box of the pixels over the threshold, widened
    # by the kernel's reach: the same result as on the whole image (nothing outside it is
    # set, and the opening reaches no farther), at the cost of the object's region only.
    bu, bv, bw, bh = cv2.boundingRect(mask)
    if bw == 0:
        return Silhouette(STATUS_NO_OBJECT, 'no object in the image')
    pad = params.open_px
    left, top = max(bu - pad, 0), max(bv - pad, 0)
    right, bottom = min(bu + bw + pad, mask.shape[1]), min(bv + bh + pad, mask.shape[0])
    region = mask[top:bottom, left:right]
    kernel = np.ones((params.open_px, params.open_px), np.uint8)
    region = cv2.morphologyEx(region, cv2.MORPH_OPEN, kernel)
    count, labels, stats, _ = cv2.connectedComponentsWithStats(region, connectivity=8)
    if count <= 1 or stats[1:, cv2.CC_STAT_AREA].max() < params.min_area_px:
        return Silhouette(STATUS_NO_OBJECT, 'no object in the image')
    label = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    lu, lv, w, h = (
        int(stats[label, k])
        for k in (cv2.CC_STAT_LEFT, cv2.CC_STAT_TOP, cv2.CC_STAT_WIDTH, cv2.CC_STAT_HEIGHT)
    )
    own = fill_holes(labels[lv : lv + h, lu : lu + w] == label)  # holes lie inside its box
    u0, v0 = left + lu, top + lv
    component = np.zeros(mask.shape, bool)
    component[v0 : v0 + h, u0 : u0 + w] = own
    cut = u0 == 0 or v0 == 0 or u0 + w >= camera.width or v0 + h >= camera.height
    result = Silhouette(
        STATUS_CUT_BY_BORDER if cut else STATUS_OK,
        'object cut by the image border' if cut else 'ok',
        mask_px=component,
    )
    # moments of the component's box, moved to the image: sums of integers, exact in float
    m = cv2.moments(own.astype(np.uint8), binaryImage=True)
    m00, m10, m01 = m['m00'], m['m10'] + u0 * m['m00'], m['m01'] + v0 * m['m00']
    result.area_px = float(m00)
    result.centroid_px = (m10 / m00, m01 / m00)
    result.axis_angle_px = wrap_half_turn(0.5 * math.atan2(2 * m['mu11'], m['mu20'] - m['mu02']))
    result.bbox_px = (u0, v0, w, h)
    contours, _ = cv2.findContours(
        own.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE, offset=(u0, v0)
    )
    outline = max(contours, key=cv2.contourArea)
    result.contour_px = cv2.approxPolyDP(outline, 1.0, True).reshape(-1, 2).astype(float)

    # the object's scores: those of score[component] in the same order, from its box only
    scores = score[v0 : v0 + h, u0 : u0 + w][own]
    # the plane of the silhouette: the object's top, from depth when there is depth
    if from_depth:
        result.top_height = params.table_height + float(np.median(scores))
    else:
        result.top_height = params.table_height + params.object_height
    _metric(result, score, scores, threshold, component, camera, params, from_depth)
    return result


def grid_cell(bbox_px, top_height, camera, params):
    """The top-view grid's cell (m): ``params.resolution``, or coarser where a pixel's
    footprint on the plane at ``top_height`` (m) around the silhouette's box centre spans
    fewer than ``params.cells_per_pixel`` of those cells."""
    if params.cells_per_pixel <= 0.0:
        return params.resolution
    u = bbox_px[0] + 0.5 * bbox_px[2]
    v = bbox_px[1] + 0.5 * bbox_px[3]
    p = camera.to_plane(np.array([u, u + 1.0, u]), np.array([v, v, v + 1.0]), top_height)
    footprint = max(
        float(np.linalg.norm(p[1, :2] - p[0, :2])), float(np.linalg.norm(p[2, :2] - p[0, :2]))
    )
    if not math.isfinite(footprint):
        return params.resolution  # the horizon: _metric refuses the view
    return max(params.resolution, footprint / params.cells_per_pixel)


def _metric(result, score, scores, threshold, component, camera, params, from_depth):
    """The metric top-view quantities of ``result``; ``scores``: ``score[component]``."""
    r = grid_cell(result.bbox_px, result.top_height, camera, params)
    corners_u = np.array(
        [result.bbox_px[0] - 2, result.bbox_px[0] + result.bbox_px[2] + 2] * 2, float
    )
    corners_v = np.array(
        [result.bbox_px[1] - 2] * 2 + [result.bbox_px[1] + result.bbox_px[3] + 2] * 2, float
    )
    corners = camera.to_plane(corners_u, corners_v, result.top_height)
    x0, y0 = corners[:, 0].min() - 0.003, corners[:, 1].min() - 0.003
    x1, y1 = corners[:, 0].max() + 0.003, corners[:, 1].max() + 0.003
    if not (np.all(np.isfinite(corners)) and max(x1 - x0, y1 - y0) <= MAX_VIEW_EXTENT):
        raise ValueError(
            f"the object's view spans more than {MAX_VIEW_EXTENT:g} m of the table (or the "
            'horizon): the camera does not look down at it'
        )
    xs = x0 + r * np.arange(int(math.ceil((x1 - x0) / r)) + 1)
    ys = y0 + r * np.arange(int(math.ceil((y1 - y0) / r)) + 1)
    score32 = np.asarray(score, dtype=np.float32)  # a float32 score is not copied

    def view(image, height, interpolation):
        """``image`` sampled on the grid at the table points (x, y, height)."""
        return cv2.warpPerspective(
            image,
            camera.plane_homography(x0, y0, r, height),
            (len(xs), len(ys)),
            flags=interpolation | cv2.WARP_INVERSE_MAP,
            borderMode=cv2.BORDER_CONSTANT,
            borderValue=0,
        )

    sampled = view(score32, result.top_height, cv2.INTER_LINEAR)
    consistent = np.ones(sampled.shape, bool)
    cell_height = np.zeros(sampled.shape)
    if from_depth:
        # Orthographic footprint from the depth map: a cell belongs to the object if at
        # some height h above it the pixel that sees (x, y, h) sees a surface at h. Parts
        # taller than the top plane would otherwise spill outward in perspective.
        consistent[:] = False
        top = float(np.percentile(scores, 99))
        for h in np.arange(params.height_threshold, top + 0.002, 0.002):
            seen = view(score32, params.table_height + h, cv2.INTER_NEAREST)
            match = np.abs(seen - np.float32(h)) < np.float32(0.0025)  # float32 throughout
            consistent |= match
            cell_height[match] = h
    inside = cv2.dilate(component.astype(np.uint8), np.ones((3, 3), np.uint8))
    near = view(inside, result.top_height, cv2.INTER_NEAREST) > 0
    # half-way between table (0) and object: an unbiased edge. With depth, half the height
    # of the object's low parts, not of its median: where tall parts cover most of the
    # view (two cubes on a ledge), half their height would leave the ledge out, and the
    # silhouette would be one cube or the other from one look to the next
    base = _base_height(scores, params) if from_depth else float(np.median(scores))
    level = max(0.5 * base, threshold if not from_depth else 0.5 * threshold)
    field = np.where(
        near & cv2.dilate(consistent.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool),
        sampled,
        0.0,
    )
    grid = fill_holes(field > level)
    # the components of ndimage.label's default (4-connected), counted by OpenCV's faster
    # labelling; labelled again by ndimage only when there is more than one
    n = cv2.connectedComponents(np.ascontiguousarray(grid, np.uint8), connectivity=4)[0] - 1
    if n > 1:
        labels, n = ndimage.label(grid)
        sizes = ndimage.sum(grid, labels, range(1, n + 1))
        grid = labels == 1 + int(np.argmax(sizes))
    result.grid, result.grid_origin, result.resolution = grid, (x0, y0), r
    rows, cols = np.nonzero(grid)
    points = cell_centres((x0, y0), r, rows, cols)  # result.cell_centres(), rows kept
    result.area = len(points) * r * r
    result.centroid = points.mean(axis=0)
    centred = points - result.centroid
    result.axis_angle = _centred_axis(centred)  # second_moments_axis(points)
    axis = np.array([math.cos(result.axis_angle), math.sin(result.axis_angle)])
    along = centred @ axis
    across = centred @ np.array([-axis[1], axis[0]])
    result.major_length = float(along.max() - along.min() + r)
    result.minor_length = float(across.max() - across.min() + r)
    heights = cell_height[rows, cols] if from_depth else np.ones(len(points))
    if _points_backwards(along, across, heights, params.direction_tolerance):
        result.axis_angle = (
            result.axis_angle + math.pi if result.axis_angle <= 0 else result.axis_angle - math.pi
        )
    # sub-cell outline: iso-contour of the filled field at the edge level, the field
    # smoothed at the scale of a pixel so that the staircase of a pixel-sharp edge
    # (depth images have no anti-aliasing) does not become a string of tiny segments
    pixel = abs(camera.position[2] - result.top_height) / camera.fx
    filled = np.where(grid, np.maximum(field, level * 2.0), np.minimum(field, level))
    filled = gaussian_filter(filled, pixel / r, np.float32)  # sub-cell to 1e-7 cells
    # marching squares only where the field reaches the level: the same contour
    bc, br, bw, bh = cv2.boundingRect((filled >= level).view(np.uint8))
    r0, c0 = (max(br - 1, 0), max(bc - 1, 0)) if bw else (0, 0)
    r1, c1 = (br + bh + 1, bc + bw + 1) if bw else filled.shape
    filled = np.pad(filled[r0:r1, c0:c1], 1)
    contours = find_contours(filled, level)
    outline = max(contours, key=lambda c: _polygon_area(c))
    xy = np.column_stack([x0 + (outline[:, 1] - 1 + c0) * r, y0 + (outline[:, 0] - 1 + r0) * r])
    result.contour = simplify_outline(xy, params.contour_tolerance)
    if from_depth:
        _occlusion(
            result,
            view(score32, params.table_height, cv2.INTER_NEAREST),
            cell_height,
            params,
            xs,
            ys,
        )


def simplify_outline(xy, tolerance):
    """A closed outline (its first point repeated last) by Douglas-Peucker within
    ``tolerance`` of the line through each kept pair: split at the point farthest from the
    first, as skimage's approximate_polygon splits it, each half by OpenCV's approxPolyDP
    (which replaced skimage's: timings and the two polygons' distance in
    docs/results/profile/README.md). Returns the vertices, the first not repeated."""
    if len(xy) < 3:
        return np.asarray(xy, float)
    origin = xy[0]
    relative = (xy - origin).astype(np.float32)  # float32 near the origin: 1e-9 m steps
    far = int(np.argmax(np.hypot(relative[:, 0], relative[:, 1])))
    if far == 0:  # every point the same
        return np.asarray(xy[:1], float)
    halves = [
        cv2.approxPolyDP(part.reshape(-1, 1, 2), tolerance, False).reshape(-1, 2)
        for part in (relative[: far + 1], relative[far:])
    ]
    vertices = np.vstack([halves[0], halves[1][1:]]).astype(float) + origin
    if len(vertices) > 1 and np.allclose(vertices[0], vertices[-1]):
        vertices = vertices[:-1]
    return vertices


def fill_holes(mask):
    """``mask`` with its holes filled: what ``scipy.ndimage.binary_fill_holes`` gives (the
    background is what a 4-connected path reaches from outside), by one flood fill."""
    padded = np.pad(mask.astype(np.uint8), 1)
    flood = padded.copy()
    cv2.floodFill(flood, None, (0, 0), 1, flags=4)
    return ((flood == 0) | (padded == 1))[1:-1, 1:-1]


def gaussian_filter(image, sigma, dtype=np.float64):
    """``image`` smoothed as ``scipy.ndimage.gaussian_filter(image, sigma)`` does it
    (reflected border, kernel cut at 4 sigma), by OpenCV's separable filter: the same
    values to rounding, several times faster (float32 five times more again)."""
    image = np.asarray(image, dtype)
    if sigma <= 0:
        return image.copy()
    size = 2 * int(4.0 * sigma + 0.5) + 1
    return cv2.GaussianBlur(image, (size, size), sigma, sigma, borderType=cv2.BORDER_REFLECT)


def _base_height(heights, params, band=0.002):
    """The top height of the object's lowest parts: the middle of the lowest ``band``-wide
    height band holding ``base_fraction`` of its pixels (a ledge under two cubes: the
    ledge), or the median height when no band holds that much."""
    edges = np.arange(params.height_threshold, float(heights.max()) + band, band)
    if len(edges) < 2:
        return float(np.median(heights))
    counts, _ = np.histogram(heights, edges)
    full = np.flatnonzero(counts >= params.base_fraction * len(heights))
    return (
        float(0.5 * (edges[full[0]] + edges[full[0] + 1]))
        if len(full)
        else float(np.median(heights))
    )


def _occlusion(result, seen, cell_height, params, xs, ys):
    """Cells next to the silhouette whose table point is hidden by something higher.

    From a single view, a part taller than the rest (a bolt standing on a ledge) hides the
    object's surface behind it: those cells are neither object nor table. Their area is
    reported with the point above the tall parts, from where a second look sees them.
    ``seen``: the heights the camera sees on the grid's table points.
    """
    near = cv2.dilate(result.grid.astype(np.uint8), np.ones((7, 7), np.uint8)).astype(bool)
    # hidden by parts above the silhouette plane (an object's own side walls do not count)
    hidden = (
        near
        & ~result.grid
        & (seen > result.top_height - params.table_height + params.height_threshold)
    )
    result.occluded_area = float(hidden.sum()) * result.resolution**2
    tall = result.grid & (cell_height > result.top_height + 0.01)
    if tall.any():
        rows, cols = np.nonzero(tall)
        result.view_point = np.array([xs[cols].mean(), ys[rows].mean()])


def _points_backwards(along, across, heights, tolerance):
    """Whether to turn the axis by pi, to give the object's frame (u along the axis, v
    across it) a canonical sense that does not flip with the object's pose.

    As in Zhang & Roessler's cell (the centre of area on the right half of the image, the
    bounding box centred), +u points from the bounding-box centre to the centre of area.
    When a silhouette is symmetric along the axis, the turn is decided by the next cue
    that is not: the third moment of the area along u; the same two across it (an L seen
    along its major axis: its corner lies towards -v); the centre of the volume under the
    depth map (a ledge with a bolt: towards the bolt). Offsets under ``tolerance`` (m)
    and third moments under 0.1 do not count; with none, the moments' sense stays.
    """
    weights = np.clip(heights, 0.0, None)
    for coordinate in (along, across):
        box_centre = 0.5 * (coordinate.max() + coordinate.min())  # centre of area at 0
        if abs(box_centre) > tolerance:
            return box_centre > 0
        square = coordinate * coordinate
        skew = float(np.mean(square * coordinate) / max(np.mean(square), 1e-12) ** 1.5)
        if abs(skew) > 0.1:
            return skew > 0
    if weights.sum() > 0:
        for coordinate in (along, across):
            volume_centre = float(coordinate @ weights / weights.sum())
            if abs(volume_centre) > tolerance:
                return volume_centre < 0
    return False


def _polygon_area(points):
    x, y = points[:, 0], points[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1)))
