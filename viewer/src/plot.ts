// A live plot of horizontal speed over time (the commanded speed dashed).

export class SpeedPlot {
  private readonly ctx: CanvasRenderingContext2D;
  private t: number[] = [];
  private v: number[] = [];
  private vd: number[] = [];

  constructor(
    private readonly canvas: HTMLCanvasElement,
    private readonly window_s = 10,
  ) {
    const ctx = canvas.getContext("2d");
    if (!ctx) throw new Error("no 2d context");
    this.ctx = ctx;
  }

  clear(): void {
    this.t = [];
    this.v = [];
    this.vd = [];
  }

  add(time: number, speed: number, desired: number): void {
    const n = this.t.length;
    if (n > 0 && time <= this.t[n - 1]) {
      if (time < this.t[n - 1]) this.clear();
      else return;
    }
    this.t.push(time);
    this.v.push(speed);
    this.vd.push(desired);
    while (this.t.length > 0 && this.t[0] < time - this.window_s) {
      this.t.shift();
      this.v.shift();
      this.vd.shift();
    }
  }

  draw(): void {
    const { ctx, canvas } = this;
    const w = canvas.width;
    const h = canvas.height;
    ctx.clearRect(0, 0, w, h);
    const n = this.t.length;
    const tEnd = n > 0 ? this.t[n - 1] : 0;
    const t0 = Math.max(0, tEnd - this.window_s);
    const vmax = Math.max(1.5, ...this.v, ...this.vd) * 1.1;
    const X = (t: number): number => 28 + ((t - t0) / this.window_s) * (w - 34);
    const Y = (v: number): number => h - 14 - (v / vmax) * (h - 22);
    ctx.strokeStyle = "#3a414c";
    ctx.fillStyle = "#9aa3ad";
    ctx.font = "10px sans-serif";
    ctx.lineWidth = 1;
    for (let v = 0; v <= vmax; v += vmax > 4 ? 1 : 0.5) {
      ctx.beginPath();
      ctx.moveTo(28, Y(v));
      ctx.lineTo(w - 4, Y(v));
      ctx.stroke();
      ctx.fillText(v.toFixed(1), 2, Y(v) + 3);
    }
    ctx.fillText(`speed (m/s), last ${this.window_s} s`, 32, h - 3);
    const line = (vals: number[], color: string, dash: number[]): void => {
      ctx.strokeStyle = color;
      ctx.setLineDash(dash);
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      vals.forEach((v, i) => (i === 0 ? ctx.moveTo(X(this.t[i]), Y(v)) : ctx.lineTo(X(this.t[i]), Y(v))));
      ctx.stroke();
      ctx.setLineDash([]);
    };
    line(this.vd, "#7f8c99", [4, 3]);
    line(this.v, "#4cd07d", []);
  }
}
