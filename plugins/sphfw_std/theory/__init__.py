"""The theory the standard plugins and the validations share, not plugins themselves: linear and
Stokes wave theory with EurOtop overtopping (``waves``), Toro's exact Riemann solver
(``riemann``), and the measures that compare a run with its analytical or published reference
(``measures``: a tank's pressure bands, a front's position, Stoker's bore, Noh's density,
Benjamin's gravity current), and the hydrostatic state a scene at rest starts from
(``hydrostatics``)."""
