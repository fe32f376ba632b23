"""The look shared by flotsam's plots: one colour per density class, the
same in every figure (Okabe & Ito's colour-blind-safe palette, light to
heavy from blue to vermilion)."""

CLASS_COLOURS = {
    1400: "#0072B2",  # blue
    1700: "#56B4E9",  # sky blue
    2000: "#009E73",  # bluish green
    2300: "#E69F00",  # orange
    2700: "#D55E00",  # vermilion
}
_OTHERS = ["#CC79A7", "#000000", "#F0E442", "#999999"]


def class_colour(density, index=0):
    """Colour of a density class [kg/m³]; classes outside the reference
    five get the palette's remaining colours by their index."""
    return CLASS_COLOURS.get(int(round(float(density))), _OTHERS[index % len(_OTHERS)])


def read_parameter(prm_text, section, entry):
    """The value of 'set entry = ...' inside 'subsection section' of a
    parameters.prm (top-level sections only, as flotsam writes them)."""
    import re

    inside = False
    for line in prm_text.splitlines():
        words = line.strip()
        if words.startswith("subsection "):
            inside = words[len("subsection "):].strip() == section
        elif words == "end":
            inside = False
        elif inside:
            m = re.match(r"set\s+(.+?)\s*=\s*(.*)$", words)
            if m and m.group(1) == entry:
                return m.group(2).strip()
    raise KeyError(f"{section}/{entry}")


def bed_weight_per_area(prm_text, medium_mass, gravity=9.81):
    """What the pressure drop carries in a fluidized 2D bed [Pa]: the
    medium (medium_mass per unit depth [kg/m]) and the particles of a slab,
    per width."""
    import math

    d = float(read_parameter(prm_text, "particles", "diameter"))
    slab = float(read_parameter(prm_text, "particles", "slab thickness")) or d
    densities = [float(x) for x in read_parameter(prm_text, "particles", "densities").split(",")]
    n_per = float(read_parameter(prm_text, "particles", "number per density"))
    particle_mass = sum(rho * n_per * math.pi * d ** 3 / 6 for rho in densities) / slab
    width = float(read_parameter(prm_text, "geometry", "width"))
    return (medium_mass + particle_mass) * gravity / width
