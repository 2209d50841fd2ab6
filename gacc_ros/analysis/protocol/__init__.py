"""The paper's evaluation protocol that every grid run goes through: the test phase of the
fittest team (section 4.5) and the specialization lesion study (section 6.2)."""
