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


# railplot's colours (lib/plot/plot_draw.c), which the report's pictures
# are drawn with, and the engine's peaks.
CURVES = [rgb(31, 119, 180), rgb(255, 127, 14), rgb(44, 160, 44),
          rgb(148, 103, 189), rgb(140, 86, 75), rgb(23, 190, 207),
          rgb(127, 127, 127), rgb(188, 189, 34)]
PSD = MEDIAN = CURVES[0]
CONF = rgb(200, 214, 235)
BAND = rgb(255, 244, 204)
PRED = rgb(90, 90, 90)
FAINT = rgb(130, 130, 130)
WL = rgb(44, 160, 44)
LABEL = PRED
PEAK = rgb(204, 0, 102)
UNEXP = rgb(224, 80, 0)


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
                # A marker: a small filled shape (a band is wide).
                xs = [q[0] for sub in p["pts"] for q in sub]
                ys = [q[1] for sub in p["pts"] for q in sub]
                small = xs and max(xs) - min(xs) <= 16 and \
                    max(ys) - min(ys) <= 16
                if not leg and small and (p["fill"] not in (None, "none")
                                          or p["tip"] is not None):
                    self.markers.append(p)
            elif tag == "circle":
                s = style(c)
                p = {"stroke": s.get("stroke"), "fill": s.get("fill"),
                     "dash": None, "d": "circle",
                     "pts": [[(float(c.get("cx")), float(c.get("cy")))]],
                     "tip": c.findtext(NS + "title"), "legend": leg,
                     "closed": True, "shape": "circle"}
                self.paths.append(p)
                if not leg:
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
                not p["legend"] and p["fill"] == "none" and
                p not in self.markers]

    def fills(self, colour):
        """Closed paths filled with colour outside the legend (bands)."""
        return [p for p in self.paths if p["fill"] == colour and
                p["stroke"] == "none" and not p["legend"] and
                p not in self.markers]

    def marks(self, colour):
        """Markers of colour (a cross is stroked in it)."""
        return [p for p in self.markers if p["fill"] == colour or
                (p["fill"] in (None, "none") and p["stroke"] == colour)]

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


def records(page):
    """{record name: its picture} from the page's record sections (the
    heading's name, HTML-unescaped)."""
    import html
    out = {}
    for name, body in re.findall(r'<section class="record"[^>]*>\s*<h3>'
                                 r'<bdi>(.*?)</bdi></h3>(.*?)</section>',
                                 page, re.S):
        m = re.search(r"<svg\b.*?</svg>", body, re.S)
        if m:
            out[html.unescape(name)] = Picture(m.group(0))
    return out
