// Mvfit.Layout.cs - 2D keypoint layouts (mvfit/layout.h).
using System;
using System.Collections.Generic;
using System.Runtime.InteropServices;

namespace Mvfit
{
    internal sealed class LayoutHandle : MvfitHandle
    {
        public LayoutHandle() { }
        protected override bool ReleaseHandle() { Native.mvfit_layout_free(handle); return true; }
    }

    /// <summary>C struct mvfit_attach_term.</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeAttachTerm
    {
        public int joint;
        public int reserved_;
        public IntPtr landmark;
        public double coef;
    }

    /// <summary>C struct mvfit_layout_desc (version 1).</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeLayoutDesc
    {
        public uint version;
        public uint num_keypoints;
        public IntPtr name;
        public IntPtr keypoint_names;
        public IntPtr weights;
        public IntPtr term_counts;
        public IntPtr terms;
        public uint num_edges;
        public uint reserved_;
        public IntPtr edges;
    }

    /// <summary>coef * (SMPL joint Joint) when Landmark is null, else coef * (the
    /// named landmark vertex).</summary>
    public sealed class AttachTerm
    {
        public int Joint = -1;
        public string Landmark;
        public double Coef = 1.0;

        public static AttachTerm ToJoint(int joint, double coef = 1.0)
        {
            return new AttachTerm { Joint = joint, Coef = coef };
        }

        public static AttachTerm ToLandmark(string name, double coef = 1.0)
        {
            return new AttachTerm { Landmark = name, Coef = coef };
        }
    }

    public sealed class KeypointDesc
    {
        public string Name;
        public double Weight = 1.0;
        public AttachTerm[] Attach;
    }

    /// <summary>An immutable keypoint layout; shareable across threads.</summary>
    public sealed class Layout : IDisposable
    {
        internal readonly LayoutHandle Handle;

        Layout(LayoutHandle h) { Handle = h; }

        public void Dispose() { Handle.Dispose(); }

        /// <summary>"BODY_25", "BODY_25B", "COCO_17", "HALPE_26" (case-insensitive).</summary>
        public static Layout Builtin(string name)
        {
            LayoutHandle h;
            Native.Check(Native.mvfit_layout_builtin(out h, Native.Utf8z(name)));
            return new Layout(h);
        }

        public static string[] BuiltinNames()
        {
            var names = new List<string>();
            for (uint i = 0; ; i++)
            {
                IntPtr p = Native.mvfit_layout_builtin_name(i);
                if (p == IntPtr.Zero) break;
                names.Add(Native.Utf8(p));
            }
            return names.ToArray();
        }

        /// <summary>A custom layout; edges are [parent, child] pairs flattened.</summary>
        public static Layout Custom(string name, KeypointDesc[] keypoints, int[] edges)
        {
            if (keypoints == null) throw new ArgumentNullException("keypoints");
            if (edges != null && edges.Length % 2 != 0) throw new ArgumentException("edges must hold pairs");
            var allocs = new List<IntPtr>();
            try
            {
                Func<byte[], IntPtr> put = bytes =>
                {
                    IntPtr p = Marshal.AllocHGlobal(Math.Max(1, bytes.Length));
                    allocs.Add(p);
                    Marshal.Copy(bytes, 0, p, bytes.Length);
                    return p;
                };
                int k = keypoints.Length;
                var names = new IntPtr[k];
                var weights = new double[k];
                var counts = new int[k];
                var terms = new List<NativeAttachTerm>();
                for (int i = 0; i < k; i++)
                {
                    KeypointDesc kp = keypoints[i];
                    names[i] = put(Native.Utf8z(kp.Name));
                    weights[i] = kp.Weight;
                    counts[i] = kp.Attach == null ? 0 : kp.Attach.Length;
                    if (kp.Attach == null) continue;
                    foreach (AttachTerm t in kp.Attach)
                        terms.Add(new NativeAttachTerm
                        {
                            joint = t.Landmark == null ? t.Joint : -1,
                            landmark = t.Landmark == null ? IntPtr.Zero : put(Native.Utf8z(t.Landmark)),
                            coef = t.Coef,
                        });
                }
                var d = new NativeLayoutDesc();
                Native.Check(Native.mvfit_layout_desc_init(ref d, 1));
                d.num_keypoints = (uint)k;
                d.name = name == null ? IntPtr.Zero : put(Native.Utf8z(name));
                d.keypoint_names = Array(allocs, names, IntPtr.Size, (p, a) => Marshal.Copy(a, 0, p, a.Length));
                d.weights = Array(allocs, weights, 8, (p, a) => Marshal.Copy(a, 0, p, a.Length));
                d.term_counts = Array(allocs, counts, 4, (p, a) => Marshal.Copy(a, 0, p, a.Length));
                int termSize = Marshal.SizeOf(typeof(NativeAttachTerm));
                IntPtr tp = Marshal.AllocHGlobal(Math.Max(1, terms.Count * termSize));
                allocs.Add(tp);
                for (int i = 0; i < terms.Count; i++)
                    Marshal.StructureToPtr(terms[i], new IntPtr(tp.ToInt64() + i * termSize), false);
                d.terms = terms.Count == 0 ? IntPtr.Zero : tp;
                int[] e = edges ?? new int[0];
                d.num_edges = (uint)(e.Length / 2);
                d.edges = e.Length == 0 ? IntPtr.Zero : Array(allocs, e, 4, (p, a) => Marshal.Copy(a, 0, p, a.Length));
                LayoutHandle h;
                Native.Check(Native.mvfit_layout_new_custom(out h, ref d));
                return new Layout(h);
            }
            finally
            {
                foreach (IntPtr p in allocs) Marshal.FreeHGlobal(p);
            }
        }

        static IntPtr Array<T>(List<IntPtr> allocs, T[] a, int elem, Action<IntPtr, T[]> copy)
        {
            if (a.Length == 0) return IntPtr.Zero;
            IntPtr p = Marshal.AllocHGlobal(a.Length * elem);
            allocs.Add(p);
            copy(p, a);
            return p;
        }

        public string Name { get { return Native.Utf8(Native.mvfit_layout_name(Handle)); } }

        public int NumKeypoints
        {
            get
            {
                uint n;
                Native.Check(Native.mvfit_layout_num_keypoints(out n, Handle));
                return (int)n;
            }
        }

        public string KeypointName(int index)
        {
            IntPtr p;
            Native.Check(Native.mvfit_layout_keypoint_name(out p, Handle, (uint)index));
            return Native.Utf8(p);
        }

        public int FindKeypoint(string name)
        {
            uint i;
            Native.Check(Native.mvfit_layout_find_keypoint(out i, Handle, Native.Utf8z(name)));
            return (int)i;
        }

        public double Weight(int index)
        {
            double w;
            Native.Check(Native.mvfit_layout_weight(out w, Handle, (uint)index));
            return w;
        }

        /// <summary>Skeleton edges, [edge][parent, child] flattened.</summary>
        public int[] Edges()
        {
            uint n;
            Native.Check(Native.mvfit_layout_num_edges(out n, Handle));
            var e = new int[2 * n];
            Native.Check(Native.mvfit_layout_edges(e, n, out n, Handle));
            return e;
        }

        public AttachTerm[] Attachment(int index)
        {
            uint n;
            int rc = Native.mvfit_layout_attachment(null, 0, out n, Handle, (uint)index);
            if (rc != (int)ErrorCode.BufferSize) Native.Check(rc);  // count query
            var raw = new NativeAttachTerm[n];
            Native.Check(Native.mvfit_layout_attachment(raw, n, out n, Handle, (uint)index));
            var terms = new AttachTerm[n];
            for (int i = 0; i < n; i++)
                terms[i] = raw[i].joint >= 0 ? AttachTerm.ToJoint(raw[i].joint, raw[i].coef)
                                             : AttachTerm.ToLandmark(Native.Utf8(raw[i].landmark), raw[i].coef);
            return terms;
        }
    }

    internal static partial class Native
    {
        [DllImport(Lib)] internal static extern int mvfit_layout_desc_init(ref NativeLayoutDesc desc, uint version);
        [DllImport(Lib)] internal static extern int mvfit_layout_builtin(out LayoutHandle layout, byte[] name);
        [DllImport(Lib)] internal static extern IntPtr mvfit_layout_builtin_name(uint i);
        [DllImport(Lib)] internal static extern int mvfit_layout_new_custom(out LayoutHandle layout, ref NativeLayoutDesc desc);
        [DllImport(Lib)] internal static extern void mvfit_layout_free(IntPtr layout);
        [DllImport(Lib)] internal static extern IntPtr mvfit_layout_name(LayoutHandle layout);
        [DllImport(Lib)] internal static extern int mvfit_layout_num_keypoints(out uint n, LayoutHandle layout);
        [DllImport(Lib)] internal static extern int mvfit_layout_keypoint_name(out IntPtr name, LayoutHandle layout, uint index);
        [DllImport(Lib)] internal static extern int mvfit_layout_find_keypoint(out uint index, LayoutHandle layout, byte[] name);
        [DllImport(Lib)] internal static extern int mvfit_layout_weight(out double w, LayoutHandle layout, uint index);
        [DllImport(Lib)] internal static extern int mvfit_layout_num_edges(out uint n, LayoutHandle layout);
        [DllImport(Lib)] internal static extern int mvfit_layout_edges(int[] edges, uint capacity, out uint count, LayoutHandle layout);
        [DllImport(Lib)] internal static extern int mvfit_layout_attachment([Out] NativeAttachTerm[] terms, uint capacity,
            out uint count, LayoutHandle layout, uint index);
    }
}
