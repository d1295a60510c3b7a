// feedcov: the ImageJ workflow users know, on one photo, with each particle's outline, for
// scoring against feedcov's photo-like scenes (tools/imagej_photo.sh). GPL-3.0-or-later.
// Usage: PhotoParticles IMAGE OUT.csv OUT.outlines [minSize]
// Image>Type>8-bit; Image>Adjust>Threshold, Default, "Dark background" ticked when
// ImageJ's legacy auto-threshold (ip.setAutoThreshold(ISODATA2, ...), which picks the side
// of the histogram's longer tail from its mode) takes the light side as the objects;
// Process>Binary>Convert to Mask, Fill Holes, Watershed; Analyze>Analyze Particles with
// "Exclude on edges" and size minSize-Infinity px (default 20, feedcov measure's
// --min-area). Writes per particle id,cx_px,cy_px,area_px (pixel count),
// hull_perimeter_px (Edit>Selection>Convex Hull of the traced outline, ImageJ's polygon
// through pixel corners, then its length), their copies area,hull_perimeter, the
// Miles-Lantuejoul weight of its box for ImageJ's edge exclusion, W H / ((W - w - 1)
// (H - h - 1)); and the traced outline (pixel corners, image frame: pixel (i, j) covers
// [i, i+1] x [j, j+1]) in feedcov measure's --outlines format.
import ij.*;
import ij.gui.*;
import ij.measure.*;
import ij.plugin.filter.ParticleAnalyzer;
import ij.plugin.frame.RoiManager;
import ij.process.*;
import java.awt.Polygon;
import java.awt.Rectangle;
import java.io.*;
import java.util.Locale;

public class PhotoParticles {
  public static void main(String[] a) throws Exception {
    long tOpen = System.nanoTime();
    ImagePlus imp = IJ.openImage(a[0]);
    if (imp == null) { System.err.println("cannot open " + a[0]); System.exit(1); }
    long t0 = System.nanoTime();
    double minSize = a.length > 3 ? Double.parseDouble(a[3]) : 20;
    Prefs.blackBackground = true;
    if (imp.getType() != ImagePlus.GRAY8) IJ.run(imp, "8-bit", "");
    ImageProcessor ip = imp.getProcessor();
    int[] hist = ip.getHistogram();
    int th = new AutoThresholder().getThreshold(AutoThresholder.Method.Default, hist);
    int mode = 0;
    for (int v = 1; v < 256; v++)
      if (hist[v] > hist[mode]) mode = v;
    // which side are the objects: ImageJ's own choice, that of its legacy auto-threshold
    // (the side of the histogram's longer tail from the mode); then "Dark background" is
    // ticked when the objects are the light side
    ImageProcessor probe = ip.duplicate();
    probe.setAutoThreshold(ImageProcessor.ISODATA2, ImageProcessor.NO_LUT_UPDATE);
    boolean dark = probe.getMinThreshold() > 0;
    ip.setAutoThreshold(dark ? "Default dark" : "Default");
    IJ.run(imp, "Convert to Mask", "");
    IJ.run(imp, "Fill Holes", "");
    IJ.run(imp, "Watershed", "");
    ip = imp.getProcessor();
    ip.setThreshold(255, 255, ImageProcessor.NO_LUT_UPDATE);
    int meas = Measurements.AREA | Measurements.CENTROID;
    int opts = ParticleAnalyzer.EXCLUDE_EDGE_PARTICLES | ParticleAnalyzer.ADD_TO_MANAGER;
    ResultsTable rt = new ResultsTable();
    RoiManager rm = new RoiManager(true);
    ParticleAnalyzer.setRoiManager(rm);
    ParticleAnalyzer pa = new ParticleAnalyzer(opts, meas, rt, minSize, Double.POSITIVE_INFINITY);
    pa.setHideOutputImage(true);
    if (!pa.analyze(imp, ip)) { System.err.println("Analyze Particles failed"); System.exit(1); }
    Roi[] rois = rm.getRoisAsArray();
    if (rois.length != rt.size()) {
      System.err.println("rois " + rois.length + " != results " + rt.size());
      System.exit(1);
    }
    int W = imp.getWidth(), H = imp.getHeight();
    double[] hull = MeasureHull.hullPerimeters(rois);
    long t1 = System.nanoTime();
    try (PrintWriter w = new PrintWriter(new FileWriter(a[1]));
         PrintWriter o = new PrintWriter(new FileWriter(a[2]))) {
      w.printf("# ImageJ %s: 8-bit, Default threshold %d (%s objects; mode %d), Convert to Mask,"
          + " Fill Holes, Watershed, Analyze Particles exclude edges, size %.0f-Infinity px%n",
          IJ.getVersion(), th, dark ? "light" : "dark", mode, minSize);
      w.println("image,id,cx_px,cy_px,area_px,hull_perimeter_px,area,hull_perimeter,weight");
      o.println("# ImageJ traced outlines (pixel corners), image frame: x y pairs in px, :W the"
          + " edge-correction weight, then # IMAGE ID");
      for (int i = 0; i < rois.length; i++) {
        Rectangle b = rois[i].getBounds();
        double wt = (double) W * H / ((W - b.width - 1.0) * (H - b.height - 1.0));
        double area = rt.getValue("Area", i);
        w.printf(Locale.ROOT, "%s,%d,%.4f,%.4f,%.1f,%.4f,%.1f,%.4f,%.9g%n", a[0], i + 1,
            rt.getValue("X", i), rt.getValue("Y", i), area, hull[i], area, hull[i], wt);
        Polygon p = rois[i].getPolygon();
        StringBuilder sb = new StringBuilder();
        for (int k = 0; k < p.npoints; k++)
          sb.append(k > 0 ? " " : "").append(p.xpoints[k]).append(' ').append(p.ypoints[k]);
        sb.append(String.format(Locale.ROOT, " :%.9g # %s %d", wt, a[0], i + 1));
        o.println(sb);
      }
    }
    System.out.printf(Locale.ROOT,
        "imagej %s particles %d threshold %d %s open %.3f s analyze %.3f s%n", a[0], rt.size(),
        th, dark ? "light-objects" : "dark-objects", (t0 - tOpen) / 1e9, (t1 - t0) / 1e9);
    System.exit(0);
  }
}
