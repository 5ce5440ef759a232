"""Rotating shafts and planetary geared rotors (seed 004): Timoshenko shaft elements, disks, bearings,
the coupling of shafts to a 3-D gearbox, and the modal, sensitivity and Campbell analyses."""
