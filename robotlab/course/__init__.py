"""The course's wing: what only the chapters need. The chapters' and assignments' manifests
(``manifests``), the chapters' first cell (``notebook``), the printer of symbolic results
(``printing``), check-yourself questions (``quiz``, ``questions/``), the audit of the report and
its proofs (``errata``, ``errata_proofs``), the report's MATLAB code and figure calls
(``report_code``, ``report_figures``), chapter figures (``schematic``, ``ik_figures``,
``path_figures``, ``ellipse_figures``) and the assignments' helpers (``exercises``). It uses the
library; the library never uses it."""
