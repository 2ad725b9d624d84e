"""``<casedef><properties>``: materials linked to mk values (DualSPHysics' JCaseProperties), for DEM.

``<properties>`` holds ``<property name="X">`` entries (child elements become values named after their tag,
with their attributes as sub-values, e.g. ``<Young_Modulus value="2.1e11"/>``; inline attributes other than
``name`` become simple values, e.g. ``Restitution_Coefficient_User="0.7"``), ``<propertyfile file= path=>``
(the ``<property>`` children of the node at ``path`` in another XML file) and ``<links>`` of ``<link
mkbound=|mkfluid=|mk= property="a + b">`` (mk lists as ``10-15,20``; several links to one mk add up). A
``<floating mkbound= property=>`` links its mkbound too. An mk's property list is sorted by name and a value is
taken from the first property that has it (JCaseProperties' lookup).

:func:`dem_materials` gives each boundary mk the four DEM values DualSPHysics' ``LoadDemData`` requires —
``Young_Modulus``, ``PoissonRatio``, ``Restitution_Coefficient``, ``Kfric`` (``value=``), with the simple
values ``Restitution_Coefficient_User`` and ``Kfric_User`` replacing the restitution and the friction.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

from ..errors import CaseError
from .model import Node


@dataclass(frozen=True)
class DemMaterial:
    """Young's modulus E [Pa], Poisson's ratio ν, restitution coefficient e, kinetic friction coefficient."""

    young: float
    poisson: float
    restitu: float
    kfric: float
    names: str = ""                  # the linked properties, "a+b"

    @property
    def tau(self) -> float:
        """(1 − ν²)/E (0 when E is 0), DualSPHysics' StDemData.tau."""
        return (1.0 - self.poisson ** 2) / self.young if self.young else 0.0


_DEM_VALUES = ("Kfric", "Restitution_Coefficient", "Young_Modulus", "PoissonRatio")


def _props_of(node: Node) -> dict[str, dict]:
    """name (lower case) -> {value name: {sub-value (lower case): text} or text} of ``<property>`` children."""
    out: dict[str, dict] = {}
    for p in node.all("property"):
        name = (p.get("name") or "").strip()
        if not name:
            raise p.error("<property> has no name", "<property name=\"...\">")
        vals: dict = {}
        for k, v in p.attrs.items():
            if k not in ("name", "comment", "units_comment") and not k.startswith("_"):
                vals[k] = v
        for c in p.children:
            vals[c.tag] = {k.lower(): v for k, v in c.attrs.items()}
        out[name.lower()] = {"name": name, "values": vals, "line": p.line, "file": p.file}
    return out


def _propertyfile(pf: Node, case_dir: str) -> dict[str, dict]:
    from .loader import to_node
    from .xml import parse_xml
    ref = pf.get("file") or ""
    path = ref if os.path.isabs(ref) else os.path.join(case_dir, ref)
    if not ref or not os.path.isfile(path):
        raise pf.error(f"<propertyfile file=\"{ref}\">: file not found ({path})", "an XML file of materials")
    root = to_node(parse_xml(path), os.path.basename(path))
    node = root
    for part in [s for s in (pf.get("path") or "").replace("/", ".").split(".") if s]:
        if node is root and node.tag == part:
            continue
        nxt = node.child(part)
        if nxt is None:
            raise pf.error(f"<propertyfile path=\"{pf.get('path')}\">: {os.path.basename(path)} has no element "
                           f"'{part}'", "the path of the <property> list in that file")
        node = nxt
    return _props_of(node)


def _mk_list(text: str, node: Node) -> list[int]:
    from .loader import parse_mklist
    return list(parse_mklist(text, node))


def linked_properties(properties: Node | None, floatings: Node | None, case_dir: str, mkboundfirst: int,
                      mkfluidfirst: int) -> tuple[dict[str, dict], dict[int, list[str]]]:
    """(properties by lower-case name, global mk -> sorted property names) of a case."""
    props: dict[str, dict] = {}
    links: dict[int, set[str]] = {}

    def link(mks, text, where):
        names = {s.strip() for s in (text or "").replace(" ", "").split("+") if s.strip()}
        for m in mks:
            links.setdefault(m, set()).update(names)
        for nm in names:
            if nm.lower() not in props:
                raise where.error(f"property '{nm}' not found", "a <property name=...> of <properties> or of its "
                                  "<propertyfile>")

    if properties is not None:
        for c in properties.children:
            if c.tag == "propertyfile":
                props.update(_propertyfile(c, case_dir))
        props.update(_props_of(properties))
        for lk_block in properties.all("links"):
            for lk in lk_block.all("link"):
                if lk.has("mkbound"):
                    mks = [m + mkboundfirst for m in _mk_list(lk.get("mkbound"), lk)]
                elif lk.has("mkfluid"):
                    mks = [m + mkfluidfirst for m in _mk_list(lk.get("mkfluid"), lk)]
                else:
                    mks = _mk_list(lk.get("mk") or "", lk)
                link(mks, lk.get("property"), lk)
    if floatings is not None:
        for f in floatings.all("floating"):
            if f.has("property"):
                link([m + mkboundfirst for m in _mk_list(f.get("mkbound", ""), f)], f.get("property"), f)
    return props, {m: sorted(v, key=str.lower) for m, v in links.items()}


def _lookup(props, names, value: str):
    for nm in names:
        vals = props[nm.lower()]["values"]
        if value in vals:
            return vals[value]
    return None


def dem_materials(properties: Node | None, floatings: Node | None, case_dir: str, blocks, file: str | None,
                  line: int | None = None) -> dict[int, DemMaterial]:
    """Global mk -> :class:`DemMaterial` for every fixed, moving and floating block (DualSPHysics' LoadDemData:
    each needs the four values; a missing one is an error naming the block)."""
    props, links = linked_properties(properties, floatings, case_dir, blocks.mkboundfirst, blocks.mkfluidfirst)
    out: dict[int, DemMaterial] = {}
    for b in blocks.blocks:
        if b.kind == "fluid":
            continue
        names = links.get(b.mk, [])
        got = {}
        for v in _DEM_VALUES:
            x = _lookup(props, names, v)
            txt = x.get("value") if isinstance(x, dict) else None
            try:
                got[v] = float(txt)
            except (TypeError, ValueError):
                raise CaseError(f"DEM (RigidAlgorithm 2): object mk={b.mk} (mkbound={b.mkrel}) has no valid {v}"
                                + (f" in its properties ({'+'.join(names)})" if names else " (no property is linked "
                                   "to it)"), file, line,
                                "a <property> with <Young_Modulus>, <PoissonRatio>, <Restitution_Coefficient> and "
                                "<Kfric value=...> linked to every boundary mk") from None
        for v, user in (("Restitution_Coefficient", "Restitution_Coefficient_User"), ("Kfric", "Kfric_User")):
            x = _lookup(props, names, user)
            if isinstance(x, str):
                try:
                    got[v] = float(x)
                except ValueError:
                    raise CaseError(f"{user}=\"{x}\" of mk={b.mk} is not a number", file, line, "a number") from None
        e_, nu, rest, mu = (got["Young_Modulus"], got["PoissonRatio"], got["Restitution_Coefficient"],
                            got["Kfric"])
        if not (math.isfinite(e_) and e_ > 0 and -1 < nu < 1 and 0 < rest <= 1 and math.isfinite(mu) and mu >= 0):
            raise CaseError(f"DEM: mk={b.mk} (mkbound={b.mkrel}, {'+'.join(names) or 'no property'}) has "
                            f"Young_Modulus {e_:g}, PoissonRatio {nu:g}, restitution {rest:g}, Kfric {mu:g}", file,
                            line, "a finite Young_Modulus > 0, -1 < PoissonRatio < 1, 0 < restitution <= 1, "
                            "a finite Kfric >= 0")
        out[b.mk] = DemMaterial(young=got["Young_Modulus"], poisson=got["PoissonRatio"],
                                restitu=got["Restitution_Coefficient"], kfric=got["Kfric"], names="+".join(names))
    return out
