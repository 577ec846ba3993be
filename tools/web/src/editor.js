// The JSON editor: a plain textarea with line numbers, and an error shown at the key it names (the
// line marked in the gutter and the text, the message just under it). No editor library: a
// scenario is a page of JSON.

import { lineOf } from './jsonpos.js';

export class JsonEditor {
  constructor(root) {
    this.root = root;
    this.area = root.querySelector('textarea');
    this.gutter = root.querySelector('.gutter-lines');
    this.marks = root.querySelector('.marks');
    this.bubble = root.querySelector('.key-error');
    this.error = null;
    this.lines = 0;
    this.listeners = [];
    this.area.addEventListener('input', () => {
      this.renumber();
      this.listeners.forEach((fn) => fn(this.area.value));
    });
    this.area.addEventListener('scroll', () => this.place());
    this.area.addEventListener('keydown', (e) => {
      // Tab indents instead of leaving the editor.
      if (e.key === 'Tab' && !e.shiftKey && !e.ctrlKey && !e.altKey) {
        e.preventDefault();
        document.execCommand('insertText', false, '  ');
      }
    });
    new ResizeObserver(() => this.place()).observe(this.area);
  }

  get text() { return this.area.value; }

  setText(text) {
    if (text === this.area.value) return;
    const top = this.area.scrollTop;
    this.area.value = text;
    this.area.scrollTop = top;
    this.renumber();
  }

  onInput(fn) { this.listeners.push(fn); }

  renumber() {
    const n = this.area.value.split('\n').length;
    if (n !== this.lines) {
      this.lines = n;
      this.gutter.textContent = Array.from({ length: n }, (_, k) => k + 1).join('\n');
    }
    this.place();
  }

  metrics() {
    const style = getComputedStyle(this.area);
    return {
      line: parseFloat(style.lineHeight),
      top: parseFloat(style.paddingTop),
      left: parseFloat(style.paddingLeft),
      char: this.charWidth ??= measureChar(style),
    };
  }

  /// Marks the text from `start` to `end` (offsets) and shows `message` under its first line.
  showError(start, end, label, message) {
    this.error = { line: lineOf(this.area.value, start), column: start - this.area.value.lastIndexOf('\n', start - 1) - 1,
      lastLine: lineOf(this.area.value, Math.max(start, end - 1)) };
    this.bubble.replaceChildren();
    if (label) {
      const key = document.createElement('code');
      key.textContent = label;
      this.bubble.append(key, ': ');
    }
    this.bubble.append(message);
    this.bubble.hidden = false;
    this.bubble.dataset.line = String(this.error.line + 1);
    this.root.classList.add('has-error');
    this.place();
  }

  clearError() {
    this.error = null;
    this.bubble.hidden = true;
    delete this.bubble.dataset.line;
    this.root.classList.remove('has-error');
    this.place();
  }

  /// Scrolls so that the error's line is in view.
  reveal() {
    if (!this.error) return;
    const m = this.metrics();
    const y = m.top + this.error.line * m.line;
    const h = this.area.clientHeight;
    if (y < this.area.scrollTop || y > this.area.scrollTop + h - 3 * m.line) this.area.scrollTop = Math.max(0, y - h / 3);
    // And across: the key at a third of the width when it is out of view.
    const x = m.left + this.error.column * m.char;
    const w = this.area.clientWidth;
    if (x < this.area.scrollLeft + m.left || x > this.area.scrollLeft + w - 8 * m.char) this.area.scrollLeft = Math.max(0, x - w / 3);
    this.place();
  }

  place() {
    const m = this.metrics();
    this.gutter.style.transform = `translateY(${m.top - this.area.scrollTop}px)`;
    this.marks.replaceChildren();
    for (const el of this.gutter.parentElement.querySelectorAll('.gutter-mark')) el.remove();
    if (!this.error) return;
    const top = m.top + this.error.line * m.line - this.area.scrollTop;
    const band = document.createElement('div');
    band.className = 'mark-line';
    band.style.top = `${top}px`;
    band.style.height = `${(this.error.lastLine - this.error.line + 1) * m.line}px`;
    this.marks.append(band);
    const gutterBox = this.root.querySelector('.gutter');
    const codeBox = this.root.querySelector('.code');
    const left = Math.max(0, Math.min(m.left + this.error.column * m.char - this.area.scrollLeft,
      codeBox.clientWidth - this.bubble.offsetWidth - 4));
    this.bubble.style.top = `${top + (this.error.lastLine - this.error.line + 1) * m.line + 2}px`;
    this.bubble.style.left = `${gutterBox.offsetWidth + left}px`;
    const g = document.createElement('div');
    g.className = 'gutter-mark';
    g.style.top = `${top}px`;
    g.style.height = `${m.line}px`;
    this.gutter.parentElement.append(g);
  }
}

function measureChar(style) {
  const c = document.createElement('canvas').getContext('2d');
  c.font = `${style.fontSize} ${style.fontFamily}`;
  return c.measureText('0000000000').width / 10;
}
