"""The workpiece edge from data: a DXF drawing (``dxf.py``), measured points or a polyline
with fillets (``points.py``), the pieces and their geometry (``pieces.py``), splines as arcs
(``biarc.py``), one chain with its corners (``chain.py``), the burr profile (``burr.py``),
and a scenario's ``[edge]`` as one contour (``section.py``)."""
