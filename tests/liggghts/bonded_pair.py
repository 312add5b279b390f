"""Input lines shared by the tests of fix bond/parallel: two bonded spheres, and a sheet
kicked with random velocities whose total energy is logged."""
from icefoam import liggghts as lr


def pair(procs="* * *", x1=0.0):
    """Two 0.75 m ice spheres in contact on the x axis, from x1 (groups first, second),
    in a box without contacts (pair_style none), ready for a bond fix."""
    return lr.PREAMBLE.format(box="-2 3 -2 2 -2 2", procs=procs) + """
create_atoms 1 single {x1} 0 0 units box
create_atoms 1 single {x2} 0 0 units box
set group all diameter 0.75 density 900
group first id 1
group second id 2
pair_style none
atom_modify sort 0 0
""".format(x1=x1, x2=x1 + 0.75)


def kicked_energy_log(every, steps, first_column="$(step)"):
    """Random velocities (0.005 m/s rms, fixed seeds), then a run of steps logging
    first_column and the total energy (kinetic, rotational, bond) every steps to energy.txt."""
    return """
variable vx atom normal(0,0.005,15485863)
variable vy atom normal(0,0.005,32452843)
variable vz atom normal(0,0.005,49979687)
velocity all set v_vx v_vy v_vz
compute spin all erotate/sphere
variable energy equal ke+c_spin+f_bonds[5]
fix log all print {every} "{first} ${{energy}}" file energy.txt screen no
run {steps}
""".format(every=every, first=first_column, steps=steps)
