"""The pictures of railreport's page as the figure engine draws them
(lib/plot/fig_svg.c): each <svg> read with xml.etree into what the report
tests count -- its plot box (the panel's clip path), its texts (position,
anchor, size, turn), its paths by colour (stroke or fill, as the engine
spells it: rgb(R%,G%,B%) to six decimals) with their points, the markers
with their tips, and the legend's entries.  Independent of the C code:
the numbers are read back from the SVG's own attributes."""

import re
import xml.etree.ElementTree as ET

NS = "{http://www.w3.org/2000/svg}"


def rgb(r, g, b):
    """A colour as the engine writes it."""
    def pct(v):
        s = "%f" % (100.0 * v / 255.0)
        s = s.rstrip("0").rstrip(".")
        return s
    return "rgb(%s%%,%s%%,%s%%)" % (pct(r), pct(g), pct(b))


# The report's colours (lib/report/report_int.h) and the engine's peaks.
PSD = rgb(31, 119, 180)
MEDIAN = rgb(31, 63, 143)
CONF = rgb(200, 214, 235)
BAND = rgb(255, 244, 204)
PRED = rgb(85, 85, 85)
FAINT = rgb(187, 187, 187)
WL = rgb(44, 160, 44)
LABEL = rgb(68, 68, 68)
PEAK = rgb(204, 0, 102)
UNEXP = rgb(224, 80, 0)
CURVES = [rgb(31, 119, 180), rgb(255, 127, 14), rgb(44, 160, 44),
          rgb(148, 103, 189), rgb(140, 86, 75)]


def style(el):
    out = {}
    for part in (el.get("style") or "").split(";"):
        if ":" in part:
            k, v = part.split(":", 1)
            out[k.strip()] = v.strip()
    return out


def points(d):
    """The (x, y) points of a path's d, by subpath: M, L and Z, h and v
    (relative), A (its end point)."""
    subs, cur, x, y = [], None, 0.0, 0.0
    tok = re.findall(r"[A-Za-z]|-?[0-9]*\.?[0-9]+(?:e[-+]?[0-9]+)?", d or "")
    i, cmd = 0, None
    while i < len(tok):
        if tok[i].isalpha():
            cmd = tok[i]
            i += 1
            if cmd in "Zz":
                continue
        if cmd in "ML":
            x, y = float(tok[i]), float(tok[i + 1])
            i += 2
            if cmd == "M":
                cur = []
                subs.append(cur)
                cmd = "L"
        elif cmd == "h":
            x += float(tok[i])
            i += 1
        elif cmd == "v":
            y += float(tok[i])
            i += 1
        elif cmd == "A":
            x, y = float(tok[i + 5]), float(tok[i + 6])
            i += 7
        else:
            raise ValueError("path command %r" % cmd)
        cur.append((x, y))
    return subs


class Picture:
    def __init__(self, src):
        self.root = ET.fromstring(src) if isinstance(src, str) else src
        self.label = self.root.get("aria-label")
        self.title = (self.root.findtext(NS + "title") or "")
        self.desc = (self.root.findtext(NS + "desc") or "")
        clip = self.root.find(".//" + NS + "clipPath/" + NS + "rect")
        self.box = tuple(float(clip.get(k)) for k in
                         ("x", "y", "width", "height")) if clip is not None \
            else None
        self.texts, self.paths, self.legend, self.markers = [], [], [], []
        self.rects = []
        self._walk(self.root, False)

    def _walk(self, el, in_legend):
        for c in el:
            tag = c.tag.replace(NS, "")
            leg = in_legend or (tag == "g" and c.get("class") == "legend")
            if tag == "text":
                m = re.search(r"rotate\(\s*(-?[0-9.]+)",
                              c.get("transform", ""))
                t = {"x": float(c.get("x")), "y": float(c.get("y")),
                     "size": float(c.get("font-size", 12)),
                     "anchor": c.get("text-anchor", "start"),
                     "rot": float(m.group(1)) if m else 0.0,
                     "fill": style(c).get("fill"), "text": c.text or "",
                     "legend": leg}
                self.texts.append(t)
                if leg:
                    self.legend.append(t["text"])
            elif tag == "path":
                s = style(c)
                p = {"stroke": s.get("stroke"), "fill": s.get("fill"),
                     "dash": s.get("stroke-dasharray"), "d": c.get("d"),
                     "pts": points(c.get("d")),
                     "tip": c.findtext(NS + "title"), "legend": leg,
                     "closed": "Z" in (c.get("d") or "")}
                self.paths.append(p)
                if p["tip"] is not None and not leg:
                    self.markers.append(p)
            elif tag == "rect":
                s = style(c)
                self.rects.append({k: float(c.get(k)) for k in
                                   ("x", "y", "width", "height")} |
                                  {"fill": s.get("fill"), "legend": leg})
            if tag not in ("text", "title", "desc"):
                self._walk(c, leg)

    def curves(self, colour):
        """Paths stroked in colour outside the legend (curves, lines)."""
        return [p for p in self.paths if p["stroke"] == colour and
                not p["legend"] and p["fill"] == "none"]

    def fills(self, colour):
        """Closed paths filled with colour outside the legend (bands)."""
        return [p for p in self.paths if p["fill"] == colour and
                p["stroke"] == "none" and not p["legend"] and
                p["tip"] is None]

    def marks(self, colour):
        return [p for p in self.markers if p["fill"] == colour]

    def xticks(self):
        """(px, value) of the x axis's tick labels: centred under the box."""
        bx, by, bw, bh = self.box
        return [(t["x"], float(t["text"])) for t in self.texts
                if t["anchor"] == "middle" and t["rot"] == 0 and
                by + bh < t["y"] < by + bh + 2 * t["size"] and
                re.match(r"^-?[0-9.e+]+$", t["text"])]

    def yticks(self):
        """(px, value) of the y axis's tick labels: right-aligned left of
        the box, their baseline 0.35 em under the tick."""
        bx = self.box[0]
        return [(t["y"] - 0.35 * t["size"], float(t["text"]))
                for t in self.texts if t["anchor"] == "end" and
                t["rot"] == 0 and t["x"] < bx and
                re.match(r"^-?[0-9.e+]+$", t["text"])]

    def labels(self):
        """The prediction labels (the report's label colour)."""
        return [t for t in self.texts if t["fill"] == LABEL]


def pictures(page):
    """Every <svg> of the page, in order."""
    return [Picture(s) for s in re.findall(r"<svg\b.*?</svg>", page, re.S)]
