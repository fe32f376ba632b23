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
