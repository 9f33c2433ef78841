"""Maps: loading, NumPy round trips, zero-copy views, distance fields, generators."""

import gc

import numpy as np
import pytest

import ofnav


def test_load_map_reads_ros_yaml_and_moving_ai(source_dir, tmp_path):
    grid = ofnav.load_map(source_dir / "maps" / "office.yaml")
    assert (grid.width, grid.height, grid.resolution) == (150, 100, 0.2)
    # A 3 x 2 Moving AI map: '@' blocked, '.' free; row 0 of the file is the top row, which is
    # row 1 (the last) of the grid.
    path = tmp_path / "tiny.map"
    path.write_text("type octile\nheight 2\nwidth 3\nmap\n@..\n...\n")
    tiny = ofnav.load_map(path)
    cells = tiny.to_numpy()
    assert cells.shape == (2, 3)
    assert cells.tolist() == [[0, 0, 0], [1, 0, 0]]


def test_to_numpy_is_a_zero_copy_read_only_view(source_dir):
    grid = ofnav.load_map(source_dir / "maps" / "office.yaml")
    a = grid.to_numpy()
    b = grid.to_numpy()
    assert a.dtype == np.uint8 and not a.flags.writeable
    # The same memory both times: a view of the grid's cells, not a copy.
    assert a.__array_interface__["data"][0] == b.__array_interface__["data"][0]
    assert not a.flags.owndata
    with pytest.raises(ValueError):
        a[0, 0] = 1
    counts = grid.counts()
    assert int((a == 0).sum()) == counts["free"] and int((a == 1).sum()) == counts["occupied"]


def test_a_view_keeps_its_grid_alive():
    view = ofnav.OccupancyGrid.from_numpy(np.eye(4, dtype=np.uint8), 0.5).to_numpy()
    gc.collect()
    assert view.tolist() == np.eye(4).tolist()


def test_from_numpy_round_trips_and_places_cells():
    cells = np.zeros((3, 5), dtype=np.int32)
    cells[0, 4] = 1  # bottom row, last column
    cells[2, 0] = 2  # top row, first column: unknown
    grid = ofnav.OccupancyGrid.from_numpy(cells, resolution=0.5, origin=(1.0, 2.0, 0.0))
    assert np.array_equal(grid.to_numpy(), cells)
    # Cell (col 4, row 0) spans x in [1 + 4 * 0.5, 1 + 5 * 0.5) = [3, 3.5), y in [2, 2.5).
    assert grid.world_to_cell(3.2, 2.1) == (4, 0)
    assert grid.cell_center(4, 0) == (3.25, 2.25)
    assert grid.world_to_cell(0.0, 0.0) is None
    assert ofnav.OccupancyGrid.from_numpy(cells.astype(bool), 0.5).to_numpy().max() == 1


@pytest.mark.parametrize(
    "array, message",
    [
        (np.zeros(4), "2-D"),
        (np.zeros((2, 2), dtype=float), "dtype float64"),
        (np.full((2, 2), 3, dtype=np.uint8), r"element \[0, 0\] is 3"),
        (np.zeros((0, 3), dtype=np.uint8), "non-empty"),
    ],
)
def test_from_numpy_refuses_bad_arrays(array, message):
    with pytest.raises(ValueError, match=message):
        ofnav.OccupancyGrid.from_numpy(array, 0.1)


def test_from_numpy_refuses_a_bad_resolution():
    with pytest.raises(ValueError, match="resolution"):
        ofnav.OccupancyGrid.from_numpy(np.zeros((2, 2), dtype=np.uint8), float("nan"))


def test_distance_field_is_the_centre_distance_in_metres():
    # One blocked cell at (col 2, row 1) of a 5 x 3 grid of 0.5 m cells, no border wall.
    cells = np.zeros((3, 5), dtype=np.uint8)
    cells[1, 2] = 1
    pm = ofnav.PlanningMap(ofnav.OccupancyGrid.from_numpy(cells, 0.5), border_is_obstacle=False)
    field = pm.distance_field()
    assert field.shape == (3, 5) and not field.flags.writeable
    # Cell (col 0, row 0) is 2 cells across and 1 down: sqrt(2^2 + 1^2) * 0.5 m.
    assert field[0, 0] == pytest.approx(np.sqrt(5.0) * 0.5, abs=1e-12)
    assert field[1, 2] == 0.0
    # Exact distance from (0.25, 0.25), cell (0, 0)'s centre, to the blocked square [1, 1.5] x
    # [0.5, 1]: dx = 0.75, dy = 0.25.
    assert pm.obstacle_distance(0.25, 0.25) == pytest.approx(np.hypot(0.75, 0.25), abs=1e-12)
    traversable = pm.traversable()
    assert traversable[1, 2] == 0 and traversable[0, 0] == 1


def test_generators_are_seeded_and_reject_unknown_keys():
    a = ofnav.generate_map("maze", width_m=6.0, height_m=6.0, seed=3)
    b = ofnav.generate_map("maze", width_m=6.0, height_m=6.0, seed=3)
    c = ofnav.generate_map("maze", width_m=6.0, height_m=6.0, seed=4)
    assert np.array_equal(a.to_numpy(), b.to_numpy())
    assert not np.array_equal(a.to_numpy(), c.to_numpy())
    assert ofnav.generator_parameters()["corridor_width_m"] == 1.2
    with pytest.raises(ValueError, match="unknown parameter 'corridor_widht_m'.*corridor_width_m"):
        ofnav.generate_map("maze", corridor_widht_m=1.0)
    with pytest.raises(ValueError, match="density"):
        ofnav.generate_map("random", density=0.95)
    with pytest.raises(ValueError, match="seed: expected an integer"):
        ofnav.generate_map("random", seed="one")
    with pytest.raises(ValueError, match="unknown"):
        ofnav.generate_map("lava")
