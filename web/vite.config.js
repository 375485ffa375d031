// The browser client's build: web/dist with relative paths, so it works from any folder the
// server serves it from.
import { defineConfig } from 'vite';

export default defineConfig({
  base: './',
  build: { outDir: 'dist', emptyOutDir: true, chunkSizeWarningLimit: 1000 },
});
