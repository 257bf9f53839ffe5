// The P(MCI) chart: one point per answered turn, the decision threshold
// (0.5) as a line, and the undecided band (P(MCI) within the stop rule's
// confidence of neither side, e.g. 0.3-0.7) shaded: a prediction inside the
// band is not confident. The uncertainty of the latest point is its outlook
// (the server's p_mci_low/p_mci_high): a fan from that point to the end of
// the budget, covering the range P(MCI) is likely (80%) to end in if the
// remaining questions are asked. Built with DOM calls (no markup strings).

const kNs = "http://www.w3.org/2000/svg";

export interface ChartPoint {
  turn: number;
  p_mci: number;
}

// The latest prediction's outlook: its range after `ahead` more answers.
export interface ChartOutlook {
  low: number;
  high: number;
  ahead: number;
}

export interface ChartGeometry {
  width: number;
  height: number;
  pad: number;
}

// The pixel position of a point (exported for the unit tests).
export function project(p: ChartPoint, maxTurn: number, g: ChartGeometry): { x: number; y: number } {
  const span = Math.max(1, maxTurn - 1);
  const x = g.pad + ((p.turn - 1) / span) * (g.width - 2 * g.pad);
  const y = g.pad + (1 - p.p_mci) * (g.height - 2 * g.pad);
  return { x: Math.round(x * 10) / 10, y: Math.round(y * 10) / 10 };
}

// The fan's polygon ("x,y x,y ..."): from the latest point to the range at
// turn last.turn + ahead; "" when there is nothing ahead (exported for the
// unit tests).
export function outlookPolygon(last: ChartPoint, o: ChartOutlook, maxTurn: number, g: ChartGeometry): string {
  if (o.ahead <= 0) return "";
  const end = last.turn + o.ahead;
  const corners = [
    project(last, maxTurn, g),
    project({ turn: end, p_mci: o.high }, maxTurn, g),
    project({ turn: end, p_mci: o.low }, maxTurn, g),
  ];
  return corners.map((q) => `${q.x},${q.y}`).join(" ");
}

function el(name: string, attrs: Record<string, string | number>): SVGElement {
  const e = document.createElementNS(kNs, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  return e;
}

export function renderChart(points: ChartPoint[], maxTurn: number, confidence: number, outlook?: ChartOutlook): SVGElement {
  const g: ChartGeometry = { width: 320, height: 140, pad: 14 };
  const svg = el("svg", { viewBox: `0 0 ${g.width} ${g.height}`, role: "img", class: "chart" });
  const last = points.at(-1);
  const title = document.createElementNS(kNs, "title");
  title.textContent = last
    ? `P(MCI) over ${points.length} answers; latest ${last.p_mci.toFixed(2)}` +
      (outlook && outlook.ahead > 0 ? `; likely ${outlook.low.toFixed(2)}-${outlook.high.toFixed(2)} after ${outlook.ahead} more` : "")
    : "P(MCI): no answer yet";
  svg.append(title);
  const top = project({ turn: 1, p_mci: confidence }, maxTurn, g).y;
  const bottom = project({ turn: 1, p_mci: 1 - confidence }, maxTurn, g).y;
  svg.append(el("rect", { x: g.pad, y: top, width: g.width - 2 * g.pad, height: bottom - top, class: "band" }));
  const mid = project({ turn: 1, p_mci: 0.5 }, maxTurn, g).y;
  svg.append(el("line", { x1: g.pad, x2: g.width - g.pad, y1: mid, y2: mid, class: "threshold" }));
  const fan = last && outlook ? outlookPolygon(last, outlook, maxTurn, g) : "";
  if (fan) svg.append(el("polygon", { points: fan, class: "outlook" }));
  const xy = points.map((p) => project(p, maxTurn, g));
  if (xy.length > 1) svg.append(el("polyline", { points: xy.map((q) => `${q.x},${q.y}`).join(" "), class: "line" }));
  for (const q of xy) svg.append(el("circle", { cx: q.x, cy: q.y, r: 3, class: "dot" }));
  return svg;
}
