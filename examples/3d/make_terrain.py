"""Write the terrain of `run-off-road.yaml` as an ESRI ASCII grid (`verge.asc`): a level road
7 m wide along X, a 12 cm kerb on its right (south) edge, a 2 m grass verge, then an
embankment falling 1.5 m over 3 m to a flat field. Run: python3 examples/3d/make_terrain.py"""

from pathlib import Path

DX, DY = 4.0, 0.25  # m: the ground varies across the road only ("dx"/"dy" header lines)
X0, X1 = -20.0, 140.0
Y0, Y1 = -16.0, 6.0


def height(y: float) -> float:
    if y >= -3.5:
        return 0.0  # road
    if y >= -5.5:
        return 0.12  # kerb and verge
    if y >= -8.5:
        return 0.12 - 1.62 * (-5.5 - y) / 3.0  # embankment, 1 : 1.85
    return -1.5  # field


def main() -> None:
    nx = int(round((X1 - X0) / DX))
    ny = int(round((Y1 - Y0) / DY))
    lines = [f"ncols {nx}", f"nrows {ny}", f"xllcorner {X0}", f"yllcorner {Y0}", f"dx {DX}", f"dy {DY}"]
    # rows from north to south; each cell centre's height
    for j in reversed(range(ny)):
        y = Y0 + (j + 0.5) * DY
        lines.append(" ".join(f"{height(y):.3f}" for _ in range(nx)))
    Path(__file__).with_name("verge.asc").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
