// Mvfit.Layout.cs - 2D keypoint layouts (mvfit/layout.h).
using System;
using System.Collections.Generic;
using System.Runtime.InteropServices;

namespace Mvfit
{
    /// <summary>mvfit_keypoint_part: the fit solves hand keypoints in a stage of
    /// their own, after the body.</summary>
    public enum KeypointPart : int { Body = 0, LeftHand = 1, RightHand = 2, Face = 3 }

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

    /// <summary>C struct mvfit_attach_offset.</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeAttachOffset
    {
        public int frame_joint;
        public int reserved_;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 3)] public double[] offset;
    }

    /// <summary>C struct mvfit_layout_desc (version 2).</summary>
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
        public IntPtr term_offsets;
    }

    /// <summary>coef * (SMPL joint Joint) when Landmark is null, else coef * (the
    /// named landmark vertex). A joint term may carry an Offset (metres, along the
    /// rest axes of joint FrameJoint's frame; -1 = the term's own joint): the point
    /// joint + Q_frame * Offset moves and turns with that bone.</summary>
    public sealed class AttachTerm
    {
        public int Joint = -1;
        public string Landmark;
        public double Coef = 1.0;
        public double[] Offset = new double[3];
        public int FrameJoint = -1;

        public static AttachTerm ToJoint(int joint, double coef = 1.0)
        {
            return new AttachTerm { Joint = joint, Coef = coef };
        }

        public static AttachTerm ToJointOffset(int joint, double[] offset, int frameJoint = -1, double coef = 1.0)
        {
            if (offset == null || offset.Length != 3) throw new ArgumentException("offset must hold 3 values");
            return new AttachTerm { Joint = joint, Coef = coef, Offset = (double[])offset.Clone(), FrameJoint = frameJoint };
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
                var offsets = new List<NativeAttachOffset>();
                for (int i = 0; i < k; i++)
                {
                    KeypointDesc kp = keypoints[i];
                    names[i] = put(Native.Utf8z(kp.Name));
                    weights[i] = kp.Weight;
                    counts[i] = kp.Attach == null ? 0 : kp.Attach.Length;
                    if (kp.Attach == null) continue;
                    foreach (AttachTerm t in kp.Attach)
                    {
                        if (t.Offset != null && t.Offset.Length != 3) throw new ArgumentException("Offset must hold 3 values");
                        terms.Add(new NativeAttachTerm
                        {
                            joint = t.Landmark == null ? t.Joint : -1,
                            landmark = t.Landmark == null ? IntPtr.Zero : put(Native.Utf8z(t.Landmark)),
                            coef = t.Coef,
                        });
                        offsets.Add(new NativeAttachOffset
                        {
                            frame_joint = t.FrameJoint,
                            offset = t.Offset == null ? new double[3] : (double[])t.Offset.Clone(),
                        });
                    }
                }
                var d = new NativeLayoutDesc();
                Native.Check(Native.mvfit_layout_desc_init(ref d, 2));
                d.num_keypoints = (uint)k;
                d.name = name == null ? IntPtr.Zero : put(Native.Utf8z(name));
                d.keypoint_names = Array(allocs, names, IntPtr.Size, (p, a) => Marshal.Copy(a, 0, p, a.Length));
                d.weights = Array(allocs, weights, 8, (p, a) => Marshal.Copy(a, 0, p, a.Length));
                d.term_counts = Array(allocs, counts, 4, (p, a) => Marshal.Copy(a, 0, p, a.Length));
                d.terms = Structs(allocs, terms);
                d.term_offsets = Structs(allocs, offsets);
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

        // A C array of structs in unmanaged memory (freed with allocs); NULL if empty.
        static IntPtr Structs<T>(List<IntPtr> allocs, List<T> items)
        {
            if (items.Count == 0) return IntPtr.Zero;
            int size = Marshal.SizeOf(typeof(T));
            IntPtr p = Marshal.AllocHGlobal(items.Count * size);
            allocs.Add(p);
            for (int i = 0; i < items.Count; i++)
                Marshal.StructureToPtr(items[i], new IntPtr(p.ToInt64() + i * size), false);
            return p;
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
            var off = new NativeAttachOffset[n];
            UIntPtr count;
            Native.Check(Native.mvfit_layout_attachment_offsets(off, new UIntPtr(n), out count, Handle, new UIntPtr((uint)index)));
            var terms = new AttachTerm[n];
            for (int i = 0; i < n; i++)
            {
                terms[i] = raw[i].joint >= 0 ? AttachTerm.ToJoint(raw[i].joint, raw[i].coef)
                                             : AttachTerm.ToLandmark(Native.Utf8(raw[i].landmark), raw[i].coef);
                terms[i].Offset = off[i].offset ?? new double[3];
                terms[i].FrameJoint = off[i].frame_joint;
            }
            return terms;
        }

        /// <summary>The body part of every keypoint: the whole-body built-ins
        /// (BODY_25_HANDS_FACE, COCO_WHOLEBODY_133, HALPE_136) mark hands and face,
        /// every other layout is all Body.</summary>
        public KeypointPart[] Parts()
        {
            UIntPtr n;
            Native.Check(Native.mvfit_layout_parts(null, UIntPtr.Zero, out n, Handle));
            var raw = new int[(int)n.ToUInt64()];
            Native.Check(Native.mvfit_layout_parts(raw, n, out n, Handle));
            var parts = new KeypointPart[raw.Length];
            for (int i = 0; i < raw.Length; i++)
            {
                if (!Enum.IsDefined(typeof(KeypointPart), raw[i]))
                    throw new MvfitException(ErrorCode.Internal, "unknown keypoint part " + raw[i]);
                parts[i] = (KeypointPart)raw[i];
            }
            return parts;
        }

        /// <summary>This layout's keypoints on `model` for `p`, as the fit
        /// evaluates them (offsets included): [K][3] flattened, NaN rows where
        /// the model cannot attach a keypoint.</summary>
        public double[] KeypointsOn(Model model, BodyParams p)
        {
            if (model == null) throw new ArgumentNullException("model");
            if (p == null) throw new ArgumentNullException("p");
            model.CheckPose(p.Pose, "Pose");
            if (p.Trans == null || p.Trans.Length != 3) throw new ArgumentException("Trans must hold 3 values");
            double[] betas = p.Betas ?? new double[0];
            int k = NumKeypoints;
            var kp = new double[3 * k];
            UIntPtr count;
            Native.Check(Native.mvfit_layout_keypoints(kp, new UIntPtr((uint)k), out count, Handle, model.Handle,
                betas.Length == 0 ? null : betas, new UIntPtr((uint)betas.Length), p.Pose, p.Trans));
            return kp;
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
        [DllImport(Lib)] internal static extern int mvfit_layout_attachment_offsets([Out] NativeAttachOffset[] offsets,
            UIntPtr capacity, out UIntPtr count, LayoutHandle layout, UIntPtr index);
        [DllImport(Lib)] internal static extern int mvfit_layout_parts([Out] int[] parts, UIntPtr capacity,
            out UIntPtr count, LayoutHandle layout);
        [DllImport(Lib)] internal static extern int mvfit_layout_keypoints([Out] double[] kp, UIntPtr capacity,
            out UIntPtr count, LayoutHandle layout, ModelHandle model, double[] betas, UIntPtr numBetas, double[] pose,
            double[] trans);
    }
}
